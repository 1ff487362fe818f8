#pragma once
// How good the odometry really is, measured against the scan matches: the odometry's noise
// model is a guess made for every robot at once (a CARMEN robot in a long corridor turns a
// tenth of a degree where the model allows three), and a prior several times too loose lets
// every small bias of the scans through, while one too tight refuses good matches.
//
// Each accepted match gives, besides its estimate, what the scans alone said: the data-only
// motion x_d = x - H^-1 g (H the scans' information, g the gradient of their cost at the
// match x) with covariance H^-1. Over the last `window` matches, the scale k^2 of the
// odometry's covariance that makes the disagreements x_d - x_odom most likely, each
// distributed as N(0, k^2 C_odom + H^-1) (each squared distance capped at its 0.999 quantile,
// so that a bad match does not decide it), is found separately for the heading and (when
// asked for) for the translation, from the matches whose scans tell at least as much as the
// odometry's model there. Because x_d does not depend on the prior, a tighter prior does not
// make the disagreements smaller and the scale does not run away; this holds for a match with
// directions left to the odometry too (pinned to it, not fused: a corridor's length, the
// translation of a turn on the spot), whose other directions still count. Until min_samples
// matches are in, the scale is 1 (the model). The scale is never below what the scans can
// tell (the median ratio of the data's variance to the model's: below it the disagreements
// are the scans' noise), and not below 1 while the disagreements are biased (bias_t).

#include <deque>

#include <Eigen/Core>

#include "tankside/core/model/pose_increment.h"

namespace tankside::core {

struct ScanMatch;

struct OdometryCalibrationOptions {
  // The last `window` matches decide. 200: long enough that a few dozen matches of one kind (a
  // run of turns in rooms where the odometry slips, a straight run where it does not) do not
  // swing the scale by a factor of two (with 60 it moved between 0.5 and 1.1 on CARMEN Intel).
  int window = 200;
  int min_samples = 15;
  // The scale's range (of k, not k^2): an odometry at most this much better or worse than
  // its model.
  double min_scale = 0.05;
  double max_scale = 10.0;
  // The translation's scale measured too (off: the model's translation covariance is kept).
  // Off by default: a wheel odometry's translation error is mostly systematic (a wheel
  // diameter, the laser's mounting angle: on CARMEN Intel about 2.7 cm forward and 2.2 cm to
  // the right per increment, the same way every time), which a covariance cannot describe; a
  // prior tightened to its size pulls every match part of the way toward the same error, and
  // the trajectory drifts with it (Intel EKF ATE 0.51 -> 1.0 m, ACES 3.1 -> 5.2 m, measured).
  bool translation = false;
  // The heading's disagreements with a mean this many standard errors from zero are the
  // odometry's systematic error (or the scans'), not noise: the heading's scale is then kept
  // at 1 or more. 3: a chance of about 0.3 % for an unbiased odometry.
  double bias_t = 3.0;

  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

class OdometryCalibration {
 public:
  OdometryCalibration() = default;
  explicit OdometryCalibration(OdometryCalibrationOptions options);

  // `odometry` with its covariance scaled by the measured factors (heading, translation).
  PoseIncrement calibrated(const PoseIncrement& odometry) const;
  // The covariance against which a match's motion is judged plausible: the model's, widened
  // where the measured odometry is worse than its model (never narrowed).
  Eigen::Matrix3d plausibility(const PoseIncrement& odometry) const;
  // One accepted match, with the raw odometry (the model's covariance) between the same two
  // scans; the prior the match was made with is the raw odometry's mean with
  // match.prior_covariance. A match without usable data information (singular
  // in heading or in translation) adds nothing for that part.
  void add(const PoseIncrement& raw_odometry, const ScanMatch& match);

  double headingScale() const { return heading_scale_; }
  // Whether the last fit found the heading's disagreements biased (bias_t).
  bool headingBiased() const { return heading_biased_; }
  double translationScale() const { return translation_scale_; }
  int headingSamples() const { return static_cast<int>(heading_.size()); }
  int translationSamples() const { return static_cast<int>(translation_.size()); }

 private:
  struct HeadingSample {
    double difference_rad = 0.0;
    double odometry_variance_rad2 = 0.0;
    double data_variance_rad2 = 0.0;
  };
  struct TranslationSample {
    Eigen::Vector2d difference_m = Eigen::Vector2d::Zero();
    Eigen::Matrix2d odometry_covariance_m2 = Eigen::Matrix2d::Zero();
    Eigen::Matrix2d data_covariance_m2 = Eigen::Matrix2d::Zero();
  };
  void refit();

  OdometryCalibrationOptions options_;
  std::deque<HeadingSample> heading_;
  std::deque<TranslationSample> translation_;
  double heading_scale_ = 1.0;
  bool heading_biased_ = false;
  double translation_scale_ = 1.0;
};

}  // namespace tankside::core
