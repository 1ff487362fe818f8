#pragma once
// Parameters of localisation and mapping: `slam.*` (which filter, how the compass is used,
// default sighting noise, scan matching), `motion.*` (odometry noise), `ekf.*` (association
// and landmark lifecycle of the EKF), `fastslam.*` and `scanmatch.*`.

#include <string>

#include "tankside/core/features/feature_parameters.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/scanmatch/scan_matcher.h"
#include "tankside/core/slam/ekf_slam.h"
#include "tankside/core/slam/fast_slam.h"
#include "tankside/core/slam/motion_model.h"

namespace tankside::core {

// How compass headings enter the filter. kAuto: as the control's heading (the seed paper's
// odometry model, eqs. 15-17) while the odometry is visual translations that carry no
// rotation of their own; as gated heading measurements with odometry that has rotation
// (wheel odometry, or visual odometry that measured its turn). kMeasurement: always gated
// measurements; kControl: always the control's heading for visual odometry.
enum class CompassUse { kAuto, kMeasurement, kControl };

struct SlamRunOptions {
  std::string filter = "ekf";  // ekf | fastslam | deadreckon
  CompassUse compass_use = CompassUse::kAuto;
  double compass_sigma_rad = 0.01745;     // 1 degree
  // Compass measurements: readings over compass_window_s are averaged into one innovation,
  // refused outside this chi-square gate (1 dof) of the heading (see compass_gate.h): a
  // disturbed compass (steel near a wall) is not believed against the odometry.
  double compass_window_s = 5.0;
  // The compass error that readings share: deviation left by the calibration (a function of
  // the heading, hard and soft iron), a wandering bias, disturbances. About 3 degrees RMS for a
  // small vehicle's compass calibrated in the tank (see the README's simulator section).
  double compass_shared_sigma_rad = 0.055;
  // ... and how long it holds: the deviation while the heading does (a leg of a tank trial
  // lasts tens of seconds), the bias for its correlation time.
  double compass_shared_time_s = 30.0;
  double compass_gate_probability = 0.99;
  double range_sigma_m = 0.10;            // sighting noise where the source gives none
  double range_sigma_per_m = 0.02;        // ... growing with range
  double bearing_sigma_rad = 0.02618;     // 1.5 degrees
  // A scan corner's covariance says how well its two lines meet, not how well a real corner
  // (rounded, chipped, partly hidden) is a point: this much position noise is added to it.
  double corner_position_sigma_m = 0.05;
  // A laser-line rangefinder's corners also carry its mounting error: a relative pitch of the
  // two laser planes against their calibration makes every depth wrong by the same fraction
  // per metre of depth (depth = baseline * fy / separation; the planes' separation at depth z
  // is baseline + pitch * z, so the depth is off by pitch * z / baseline relative). Aligned
  // by eye, the planes are parallel to about 1e-3 rad; with a 0.1 m baseline that is 1 % per
  // metre: 4 cm at 2 m, 9 cm at 3 m. The corner's range sigma grows by this times range^2.
  // Dense scans (a lidar) do not have it.
  double rangefinder_range_error_per_m = 0.01;
  // Scans closer together than this in time give their corners to the filter only once: a
  // 30 Hz rangefinder sees the same corners from nearly the same place, with nearly the same
  // error, and counting each frame as new evidence makes the filter overconfident.
  double scan_update_interval_s = 0.2;
  double initial_position_sigma_m = 1e-3; // of the start pose
  double initial_heading_sigma_rad = 1e-3;
  // Logged velocities take effect this long after their stamp (commanded velocities lead the
  // motion by the actuator's lag; 0 for measured ones).
  double velocity_delay_s = 0.0;
  // ... and when exactly is not known: each change of velocity adds the motion error of this
  // much timing error (one sigma; see velocityChangeCovariance). A command that jumps, as a
  // pilot's or a planner's does, moves the vehicle only as fast as its actuators follow.
  double velocity_timing_sigma_s = 0.05;
  OdometryNoise odometry;
  // An observation set holds at most this many observations, the nearest kept, the others
  // refused and counted: association and update cost grow with the set, and a source that
  // reports thousands of sightings at one time is faulty, not informative.
  int max_observations_per_set = 64;
  // Dense scans (kDenseScanMinReadings or more) are matched to the previous one, and the
  // match, with the odometry as its prior, becomes the motion between them (the odometry
  // is held back until the scan arrives); a refused match leaves the odometry as it was.
  bool scan_matching = true;
  ScanMatcherOptions scan_matcher;
  EkfSlamOptions ekf;
  FastSlamOptions fastslam;
  // Corners from range scans: a fixed profile, or (nullopt) the one that fits each scan.
  std::optional<FeatureProfile> feature_profile;
  FeatureOptions rangefinder_features = FeatureOptions::forProfile(FeatureProfile::kRangefinder);
  FeatureOptions dense_features = FeatureOptions::forProfile(FeatureProfile::kDense);

  void check() const;
};

// The covariance of a scan corner as an observation: the corner's own (how well its lines
// meet) with `corner_sigma_m` of isotropic position noise and, for a rangefinder's corner,
// the range error `range_error_per_m` * range^2 (see SlamRunOptions).
Eigen::Matrix2d cornerObservationCovariance(const Eigen::Matrix2d& corner_covariance_range_bearing, double range_m,
                                            double corner_sigma_m, double range_error_per_m);

void defineSlamParameters(ParameterRegistry& registry);
// The `slam.*`, `motion.*`, `ekf.*`, `fastslam.*` and `scanmatch.*` specs alone, defined once:
// the options' check() of the filters read their ranges here.
const ParameterRegistry& slamParameterCatalogue();
// Throws ParameterError / std::invalid_argument naming a refused value.
SlamRunOptions slamRunOptionsFrom(const ParameterRegistry& registry);

// Registers `<prefix>.association`, `<prefix>.gate_m`, ... for one filter's association.
void defineAssociationParameters(ParameterRegistry& registry, const std::string& prefix);
AssociationOptions associationOptionsFrom(const ParameterRegistry& registry, const std::string& prefix);

}  // namespace tankside::core
