#pragma once
// Runs a localisation filter over a stream of sensor events, the same way for a text log, a
// mission log or the live pipeline: controls become predictions, compass readings gated
// heading updates or controls (slam.compass_use), landmark sightings and scan corners
// observation sets. Ground truth is kept aside for evaluation and never reaches the filter.

#include <deque>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tankside/core/features/feature_extractor.h"
#include "tankside/core/model/sensor_event.h"
#include "tankside/core/model/trajectory.h"
#include "tankside/core/scanmatch/odometry_calibration.h"
#include "tankside/core/scanmatch/local_scan_map.h"
#include "tankside/core/scanmatch/scan_matcher.h"
#include "tankside/core/slam/compass_gate.h"
#include "tankside/core/slam/odometry_gap.h"
#include "tankside/core/slam/slam_filter.h"
#include "tankside/core/slam/slam_parameters.h"

namespace tankside::core {

struct SlamRunCounts {
  std::size_t predictions = 0;
  std::size_t headings = 0;
  std::size_t headings_refused = 0;  // compass readings whose window fell outside the gate
  // Compass windows taken after refusals for longer than the shared error holds, the pose
  // uncertainty widened first (compass_gate.h).
  std::size_t compass_recoveries = 0;
  std::size_t observation_sets = 0;
  std::size_t observations_used = 0;
  std::size_t observations_rejected = 0;
  std::size_t landmarks_added = 0;
  std::size_t scans = 0;
  std::size_t corners = 0;       // corners found in scans and offered to the filter
  std::size_t scans_matched = 0;  // dense scans whose match to the previous one was the motion
  std::size_t scan_matches_refused = 0;  // ... and those whose match was refused (odometry used)
  std::size_t scan_matches_overruled = 0;  // ... matched, but not followed (odometry_agreement.h)
  std::size_t truth_samples = 0;
  // Events refused by implausibleReading() (a NaN heading, a range of 1e308): skipped, the
  // first reasons kept in SlamRunner::skipReasons().
  std::size_t readings_skipped = 0;
  // Observation sets (or sightings of new known ids) left out because the map had reached
  // SlamRunner::landmarkLimit().
  std::size_t sightings_beyond_landmark_limit = 0;
  // Bounds on the work of one step: observations beyond slam.max_observations_per_set,
  // sets whose joint association ran out of its node budget, and new landmarks refused
  // because the map was full.
  std::size_t observations_beyond_limit = 0;
  std::size_t association_budget_exhausted = 0;
  std::size_t landmarks_refused_at_limit = 0;
};

class SlamRunner {
 public:
  // known_ids: use the sightings' ids for association (gated against outliers).
  SlamRunner(const SlamRunOptions& options, const Pose2& initial_pose, bool known_ids);
  // A copy has a filter of its own (SlamFilter::clone): a checkpoint to re-run from.
  SlamRunner(const SlamRunner& other);
  SlamRunner& operator=(const SlamRunner& other);
  SlamRunner(SlamRunner&&) = default;
  SlamRunner& operator=(SlamRunner&&) = default;

  void process(const SensorEvent& event);

  const SlamFilter& filter() const { return *filter_; }
  // The map never grows past this many landmarks: the filter's own `ekf.max_landmarks` or
  // `fastslam.max_landmarks` (an EKF's covariance is quadratic in it), so a log with tens of
  // thousands of distinct ids is cut off, counted, not run out of memory.
  int landmarkLimit() const;
  const std::vector<TrajectoryRow>& trajectory() const { return trajectory_; }
  const std::vector<TruthSample>& truth() const { return truth_; }
  const SlamRunCounts& counts() const { return counts_; }
  // Why the first skipped readings were skipped ("t=12.5 s heading: heading_rad nan is not
  // finite"), at most kKeptSkipReasons of them.
  static constexpr std::size_t kKeptSkipReasons = 10;
  const std::vector<std::string>& skipReasons() const { return skip_reasons_; }
  // The last dense scan's match (nullopt before the second dense scan).
  const std::optional<ScanMatch>& lastScanMatch() const { return last_scan_match_; }
  // The lines and corners of the last scan whose corners were offered to the filter (body
  // frame), each corner with the landmark it was associated with (-1: new or rejected).
  const std::vector<LineFeature>& lastLines() const { return last_lines_; }
  const std::vector<CornerFeature>& lastCorners() const { return last_corners_; }
  // The pairings of the last observation set (sightings or corners).
  const std::vector<AssociationLink>& lastLinks() const { return last_links_; }
  // Wall time spent inside the filter's predict and correct calls.
  double filterSeconds() const { return filter_seconds_; }
  // Wall time spent preparing and matching dense scans (not in filterSeconds()).
  double scanMatchingSeconds() const { return scan_matching_seconds_; }

 private:
  void advanceTo(double t_s);  // applies due delayed velocities, then predicts to t_s
  // Holds a velocity from now on, adding the change's timing error and lag error.
  void holdVelocity(double forward_mps, double yaw_rate_radps);
  void predictTo(double t_s);
  void record(double t_s);
  Observation toObservation(const LandmarkSighting& sighting) const;
  void correct(const std::vector<Observation>& observations, Stamp stamp);
  // Odometry goes to the filter, or waits for the next dense scan's match.
  bool holdingOdometry() const { return !dense_scan_map_.empty(); }
  void applyOdometry(const PoseIncrement& increment);
  void matchDenseScan(const RangeScan& scan);
  void correctWithCorners(const RangeScanEvent& scan, double t_s, FeatureProfile profile);
  // The compass is the visual odometry's heading (seed eqs. 15-17), not a measurement.
  bool compassIsControl() const;
  // A compass reading into the gate's window; the window's mean, unless refused, to the filter.
  void correctHeading(const HeadingMeasurement& heading);

  SlamRunOptions options_;
  bool known_ids_;
  std::unique_ptr<SlamFilter> filter_;
  FeatureExtractor rangefinder_features_;
  FeatureExtractor dense_features_;
  ScanMatcher scan_matcher_;
  OdometryCalibration odometry_calibration_;
  CompassGate compass_gate_;
  LocalScanMap dense_scan_map_;  // what the next dense scan is matched against
  OdometryAgreement odometry_agreement_;
  std::optional<PoseIncrement> held_odometry_;  // since the last dense scan
  std::optional<ScanMatch> last_scan_match_;
  std::vector<TrajectoryRow> trajectory_;
  std::vector<TruthSample> truth_;
  std::vector<LineFeature> last_lines_;
  std::vector<CornerFeature> last_corners_;
  std::vector<AssociationLink> last_links_;
  SlamRunCounts counts_;
  std::vector<std::string> skip_reasons_;
  std::set<int> known_ids_seen_;  // with known ids: the ids the map holds
  double filter_seconds_ = 0.0;
  double scan_matching_seconds_ = 0.0;

  std::optional<double> last_t_s_;
  struct HeldVelocity {
    double forward_mps = 0.0;
    double yaw_rate_radps = 0.0;
  };
  std::optional<HeldVelocity> velocity_;
  // Timing error of the velocity changes since the last prediction (velocityChangeCovariance).
  Eigen::Matrix3d velocity_change_covariance_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d velocity_change_lag_error_ = Eigen::Vector3d::Zero();  // velocityChangeLagError's sum
  struct PendingVelocity {
    double effective_t_s = 0.0;
    HeldVelocity velocity;
  };
  std::deque<PendingVelocity> pending_velocities_;
  std::optional<double> last_delta_t_s_;
  std::optional<double> last_vo_t_s_;
  bool last_vo_had_rotation_ = false;
  OdometryGap vo_gap_;  // motion the visual odometry may have missed between late increments
  std::optional<double> last_scan_update_t_s_;
  std::optional<double> heading_rad_;
};

}  // namespace tankside::core
