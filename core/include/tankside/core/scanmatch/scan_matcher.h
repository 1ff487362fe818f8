#pragma once
// The motion between two dense 2D range scans, by point-to-line ICP with the odometry as a
// prior: the odometry that a dense laser's robot reports drifts (wheel slip, a wheel's
// diameter off by a percent turns the heading a few degrees per metre), while two scans of
// the same walls a metre apart pin the motion to centimetres and a fraction of a degree.
//
// The estimate minimises
//   sum_i rho(n_i . (R(theta) p_i + t - q_i)) / sigma^2 + (xi - xi_odom)^T C_odom^-1 (xi - xi_odom)
// over xi = (t, theta), where p_i is a point of the current scan, q_i its nearest point of the
// previous scan and n_i the normal of the previous scan's surface there (from a line fitted to
// its neighbours in scan order), rho a Cauchy kernel. Where the walls leave a direction open (a
// straight corridor), the odometry's prior fills it, and the covariance, the inverse of the
// Gauss-Newton Hessian, says so. A match that ends far outside the odometry's uncertainty, or
// that pairs too few points, is refused and the odometry is used as it was.
//
// Body frame (+x forward, +y left), metres and radians; the increment is
// previous_from_current, like the odometry's.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/model/pose_increment.h"
#include "tankside/core/model/range_scan.h"
#include "tankside/core/scanmatch/local_scan_map_options.h"
#include "tankside/core/scanmatch/odometry_agreement.h"
#include "tankside/core/scanmatch/odometry_calibration.h"

namespace tankside::core {

struct ScanMatcherOptions {
  // Gauss-Newton iterations at most; the match usually settles in 10-20.
  int max_iterations = 40;
  // A current point pairs with the nearest previous point within this distance; the distance
  // shrinks linearly from the first to the last value over the first shrink_iterations.
  double initial_pair_distance_m = 1.0;
  double final_pair_distance_m = 0.25;
  int shrink_iterations = 10;
  // Half-width of the coarse search of the heading around the odometry's, before the
  // Gauss-Newton iterations (0 turns it off), and its step.
  double heading_search_rad = 0.25;
  double heading_search_step_rad = 0.01;
  // Reference normals: from the readings within this many beams either side, within
  // normal_max_distance_m of the point, fitting a line with RMS residual at most
  // normal_max_residual_m (clutter and corners give no normal and pair with nothing).
  int normal_neighbours = 3;
  double normal_max_distance_m = 0.5;
  double normal_max_residual_m = 0.03;
  // Residual of one point on its line (range noise, wall texture, the reference's own noise),
  // and the Cauchy kernel's scale.
  double point_sigma_m = 0.05;
  double robust_scale_m = 0.1;
  // Neighbouring residuals are not independent (the same wall, the same reference points):
  // the scans' information is counted as if at most this many points were independent.
  double max_independent_points = 30.0;
  // A match must pair at least this share of the current scan's valid points (turning into a
  // room leaves about a quarter of the view shared with the corridor before) and at least
  // min_pairs points ...
  double min_paired_fraction = 0.2;
  int min_pairs = 20;
  // ... and end within this squared Mahalanobis distance of the odometry (3 degrees of
  // freedom; 21.1 is the 0.9999 chi-square quantile).
  double max_odometry_mahalanobis2 = 21.1;
  // A reference normal is fitted to a few neighbours and is off by an angle whose variance
  // the fit gives; a point paired with it at a tangential distance d has that much more
  // residual variance, d^2 times it. Counted (the default), a point far along a wall from its
  // partner (a wall seen at a grazing angle, a long corridor's far walls) weighs as little as
  // it tells.
  bool normal_uncertainty = true;
  // Directions in which the scans tell next to nothing: with the data's information whitened
  // by the odometry's, eigenvalues below this ratio mark directions the match leaves to the
  // odometry, mean and uncertainty both (a straight corridor's length), so that the pairing's
  // biases cannot slide the match along them. 0.1: the scans would change the variance there
  // by under 10 %. (At 1, "less than the odometry", frequent scans a centimetre apart leave
  // real information to an odometry that is 3 % long.) 0 turns it off.
  double degenerate_information_ratio = 0.1;
  // The odometry's covariance scaled by what the recent matches measured of it
  // (odometry_calibration.h, `calibration`) before it is a match's prior; off: the model's as
  // it is. The plausibility gate stays with the model's covariance (widened where the
  // odometry measured worse, never narrowed), and a refused match hands back the model's.
  // On by default: a CARMEN robot's odometry is several times better in heading than the
  // model made for every robot, and a prior that loose lets every small bias of the scans
  // through (EKF ATE, frame-to-frame: ACES 3.15 -> 1.95 m, Infinite Corridor 28.5 -> 11.9 m,
  // Intel 0.51 -> 0.55 m). The calibration measures the odometry no finer than the scans
  // themselves can, so an odometry whose turns are a few percent short every time is not
  // trusted beyond what the matches saw (SlamRunner.MatchedDenseScansReplaceOdometryThatDrifts).
  bool calibrate_odometry = true;
  OdometryCalibrationOptions calibration;
  // A match given a prior tighter than the odometry's model (the calibrated one) that ends
  // beyond this squared Mahalanobis distance of it is made again with the model's covariance
  // as the prior (11.3: the 0.99 chi-square quantile, 3 degrees of freedom): the measured
  // odometry is trusted for its usual error, not for its rare large ones.
  double prior_conflict_mahalanobis2 = 11.3;
  // What a scan is matched against (local_scan_map.h): the defaults, the scan before it.
  LocalScanMapOptions map;
  // The guard against scans that steadily disagree with the odometry (odometry_agreement.h).
  OdometryAgreementOptions agreement;

  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

// The points that have a normal, bucketed in square cells, for nearest-point queries.
struct PointGrid {
  double cell_m = 0.5;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // corner of cell (0, 0)
  int columns = 0;
  int rows = 0;
  std::vector<int> cell_start;  // columns * rows + 1 offsets into point_indices
  std::vector<int> point_indices;
};

// The grid of the points that have a normal (a zero normal: left out).
PointGrid buildPointGrid(const std::vector<Eigen::Vector2d>& points, const std::vector<Eigen::Vector2d>& normals);

// A scan's valid points and, where its surface is locally straight, their normals.
struct PreparedScan {
  std::vector<Eigen::Vector2d> points_m;
  std::vector<Eigen::Vector2d> normals;  // zero where the point has no normal
  std::vector<double> normal_variances_rad2;  // of each normal's direction, from its fit
  PointGrid grid;
  std::size_t withNormals() const;
  // The nearest point with a normal within max_distance_m of p, or -1.
  int nearestWithNormal(const Eigen::Vector2d& p, double max_distance_m, double* squared_distance_m2) const;
};

enum class ScanMatchStatus {
  kMatched,
  kTooFewPoints,       // a scan has fewer than 10 points (with normals, for the previous one)
  kTooFewPairs,        // fewer than min_paired_fraction or min_pairs points found a partner
  kFarFromOdometry,    // the match ended outside the odometry's max_odometry_mahalanobis2
  kNotPositiveDefinite // the Hessian was singular (no prior information and no walls)
};

const char* scanMatchStatusName(ScanMatchStatus status);

struct ScanMatch {
  ScanMatchStatus status = ScanMatchStatus::kTooFewPoints;
  // The matched increment and its covariance; the odometry prior when refused.
  PoseIncrement increment;
  int paired_points = 0;
  int iterations = 0;
  double rms_residual_m = 0.0;  // of the paired points along their normals
  double odometry_mahalanobis2 = 0.0;  // against the plausibility covariance (the prior's by default)
  double prior_mahalanobis2 = 0.0;     // against the prior's covariance
  // The prior the match was made with (its covariance), and whether it is the odometry's model
  // after the tighter prior conflicted with the scans (prior_conflict_mahalanobis2).
  Eigen::Matrix3d prior_covariance = Eigen::Matrix3d::Zero();
  bool from_model_prior = false;
  // The smallest eigenvalue of the data's information whitened by the odometry's (how much
  // the scans tell in their weakest direction, against the odometry), and how many
  // directions fell below degenerate_information_ratio and were left to the odometry.
  double weakest_information_ratio = 0.0;
  int degenerate_directions = 0;
  // The scans' own information about (x, y, theta) at the match, without the prior's, and
  // the gradient of their cost there: the scans alone put the motion at
  // increment - data_information^-1 data_gradient, in every direction, pinned or not.
  Eigen::Matrix3d data_information = Eigen::Matrix3d::Zero();
  Eigen::Vector3d data_gradient = Eigen::Vector3d::Zero();
  bool matched() const { return status == ScanMatchStatus::kMatched; }
};

class ScanMatcher {
 public:
  // Throws std::invalid_argument when the options are refused by check().
  explicit ScanMatcher(ScanMatcherOptions options);

  PreparedScan prepare(const RangeScan& scan) const;
  // The motion previous_from_current; `odometry` is the prior (its covariance must be
  // positive definite).
  ScanMatch match(const PreparedScan& previous, const PreparedScan& current,
                  const PoseIncrement& odometry) const;
  // The same, with the plausibility gate (max_odometry_mahalanobis2) judged against
  // `plausibility_covariance` instead of the prior's: a prior tightened by what the recent
  // matches measured of the odometry (odometry_calibration.h) must not make a motion that the
  // odometry's own model allows look implausible. Positive definite, or std::invalid_argument.
  ScanMatch match(const PreparedScan& previous, const PreparedScan& current, const PoseIncrement& odometry,
                  const Eigen::Matrix3d& plausibility_covariance) const;
  const ScanMatcherOptions& options() const { return options_; }

 private:
  ScanMatch solve(const PreparedScan& previous, const PreparedScan& current, const PoseIncrement& odometry,
                  const Eigen::Matrix3d& plausibility_covariance) const;
  ScanMatcherOptions options_;
};

}  // namespace tankside::core
