#include "tankside/core/slam/slam_parameters.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tankside/core/scanmatch/scan_match_parameters.h"
#include "tankside/core/slam/fast_slam_parameters.h"

namespace tankside::core {

void SlamRunOptions::check() const {
  const ParameterRegistry& specs = slamParameterCatalogue();
  requireParameterValue(specs, "slam.filter", filter);
  for (const auto& [name, value] : {std::pair{"slam.compass_sigma_rad", compass_sigma_rad},
                                    std::pair{"slam.compass_window_s", compass_window_s},
                                    std::pair{"slam.compass_shared_sigma_rad", compass_shared_sigma_rad},
                                    std::pair{"slam.compass_shared_time_s", compass_shared_time_s},
                                    std::pair{"slam.compass_gate_probability", compass_gate_probability},
                                    std::pair{"slam.range_sigma_m", range_sigma_m},
                                    std::pair{"slam.range_sigma_per_m", range_sigma_per_m},
                                    std::pair{"slam.bearing_sigma_rad", bearing_sigma_rad},
                                    std::pair{"slam.scan_update_interval_s", scan_update_interval_s},
                                    std::pair{"slam.corner_position_sigma_m", corner_position_sigma_m},
                                    std::pair{"slam.rangefinder_range_error_per_m", rangefinder_range_error_per_m},
                                    std::pair{"slam.initial_position_sigma_m", initial_position_sigma_m},
                                    std::pair{"slam.initial_heading_sigma_rad", initial_heading_sigma_rad},
                                    std::pair{"motion.velocity_delay_s", velocity_delay_s},
                                    std::pair{"motion.velocity_timing_sigma_s", velocity_timing_sigma_s}}) {
    requireParameterValue(specs, name, value);
  }
  requireParameterValue(specs, "slam.max_observations_per_set", max_observations_per_set);

  odometry.check();
  ekf.check();
  fastslam.check();
  rangefinder_features.check();
  dense_features.check();
  scan_matcher.check();
}

Eigen::Matrix2d cornerObservationCovariance(const Eigen::Matrix2d& corner_covariance_range_bearing, double range_m,
                                            double corner_sigma_m, double range_error_per_m) {
  Eigen::Matrix2d covariance = corner_covariance_range_bearing;
  // Isotropic position noise seen in range and bearing: sigma along, sigma / r across.
  covariance(0, 0) += corner_sigma_m * corner_sigma_m;
  covariance(1, 1) += corner_sigma_m * corner_sigma_m / std::max(range_m * range_m, 1e-6);
  const double scale_sigma_m = range_error_per_m * range_m * range_m;
  covariance(0, 0) += scale_sigma_m * scale_sigma_m;
  return covariance;
}

void defineAssociationParameters(ParameterRegistry& r, const std::string& prefix) {
  const AssociationOptions d;
  r.define(ParameterSpec::choice(prefix + ".association", associationMethodName(d.method),
                                 {"nearest", "mahalanobis", "joint"},
                                 "data association: the seed's nearest-in-distance rule, "
                                 "per-observation chi-square gate, or joint compatibility"));
  r.define(ParameterSpec::real(prefix + ".gate_m", d.gate_m, "m", 0.01, 100.0,
                               "nearest association: largest distance between a sighting and its landmark"));
  r.define(ParameterSpec::real(prefix + ".gate_probability", d.gate_probability, "", 0.5, 0.999999,
                               "chi-square gate of a match (probability mass inside it)"));
  r.define(ParameterSpec::real(prefix + ".new_landmark_probability", d.new_landmark_probability, "",
                               0.5, 0.99999999,
                               "a sighting farther than this gate from every landmark starts a new one"));
  r.define(ParameterSpec::real(prefix + ".known_id_gate_probability", d.known_id_gate_probability, "",
                               0.5, 0.99999999,
                               "with known ids, a sighting outside this gate is an outlier"));
  r.define(ParameterSpec::integer(prefix + ".max_search_nodes", d.max_search_nodes, "", 1, 100000000,
                                  "joint association: nodes of the search visited at most per observation set; "
                                  "beyond it only unambiguous pairings are made"));
}

AssociationOptions associationOptionsFrom(const ParameterRegistry& r, const std::string& prefix) {
  AssociationOptions o;
  o.method = associationMethodFromName(r.text(prefix + ".association"));
  o.gate_m = r.real(prefix + ".gate_m");
  o.gate_probability = r.real(prefix + ".gate_probability");
  o.new_landmark_probability = r.real(prefix + ".new_landmark_probability");
  o.known_id_gate_probability = r.real(prefix + ".known_id_gate_probability");
  o.max_search_nodes = static_cast<long>(r.integer(prefix + ".max_search_nodes"));
  o.check(prefix);
  return o;
}

const ParameterRegistry& slamParameterCatalogue() { return parameterCatalogue<defineSlamParameters>(); }

void defineSlamParameters(ParameterRegistry& r) {
  const SlamRunOptions d;
  r.define(ParameterSpec::choice("slam.filter", d.filter, {"ekf", "fastslam", "deadreckon"},
                                 "localisation filter"));
  r.define(ParameterSpec::choice("slam.compass_use", "auto", {"auto", "measurement", "control"},
                                 "compass as a gated heading measurement, or as the control's heading "
                                 "(the seed's odometry model); auto: the control's while the odometry is "
                                 "visual translations without a measured turn, a measurement otherwise"));
  r.define(ParameterSpec::real("slam.compass_sigma_rad", d.compass_sigma_rad, "rad", 1e-5, 1.0,
                               "compass noise (one sigma)"));
  r.define(ParameterSpec::real("slam.compass_window_s", d.compass_window_s, "s", 0.0, 60.0,
                               "compass measurements: the readings over this long are averaged into one innovation "
                               "before the gate (a disturbance that holds stands out from the noise); 0: each alone"));
  r.define(ParameterSpec::real("slam.compass_shared_sigma_rad", d.compass_shared_sigma_rad, "rad", 0.0, 1.0,
                               "compass measurements: the error a window's readings share (a disturbance, a "
                               "deviation), which their mean keeps (one sigma)"));
  r.define(ParameterSpec::real("slam.compass_shared_time_s", d.compass_shared_time_s, "s", 0.0, 3600.0,
                               "compass measurements: how long the shared error holds; the windows within this "
                               "time tell it once between them, not once each (0: within a window only)"));
  r.define(ParameterSpec::real("slam.compass_gate_probability", d.compass_gate_probability, "", 0.5, 0.999999,
                               "compass measurements: a window's mean innovation outside this chi-square gate of "
                               "the heading is refused"));
  r.define(ParameterSpec::real("slam.range_sigma_m", d.range_sigma_m, "m", 1e-4, 10.0,
                               "sighting range noise where the source gives none (one sigma)"));
  r.define(ParameterSpec::real("slam.range_sigma_per_m", d.range_sigma_per_m, "", 0.0, 1.0,
                               "sighting range noise added per metre of range"));
  r.define(ParameterSpec::real("slam.bearing_sigma_rad", d.bearing_sigma_rad, "rad", 1e-5, 1.0,
                               "sighting bearing noise where the source gives none (one sigma)"));
  r.define(ParameterSpec::real("slam.scan_update_interval_s", d.scan_update_interval_s, "s", 0.0, 60.0,
                               "scans closer in time than this give their corners once (repeated views of a corner "
                               "share their error); 0 uses every scan"));
  r.define(ParameterSpec::real("slam.corner_position_sigma_m", d.corner_position_sigma_m, "m", 0.0, 5.0,
                               "position noise added to a scan corner for how far a real corner is "
                               "from an ideal point"));
  r.define(ParameterSpec::real("slam.rangefinder_range_error_per_m", d.rangefinder_range_error_per_m, "1/m", 0.0, 1.0,
                               "a laser-line rangefinder's relative range error per metre of range (the laser "
                               "planes' relative pitch over their baseline): its corners' range sigma grows by "
                               "this times range^2; not for dense scans"));
  r.define(ParameterSpec::flag("slam.scan_matching", d.scan_matching,
                               "dense scans (60 readings or more) are matched to the previous one and the "
                               "match, with the odometry as its prior, is the motion between them; the "
                               "odometry waits for the next scan"));
  r.define(ParameterSpec::integer("slam.max_observations_per_set", d.max_observations_per_set, "", 1, 100000,
                                  "an observation set keeps at most this many sightings (the nearest); the rest "
                                  "are refused and counted"));
  r.define(ParameterSpec::integer("slam.consistency_window_dof", ConsistencyMonitorOptions{}.window_dof, "", 2, 100000,
                                  "consistency check: degrees of freedom (2 per pairing) of the window of "
                                  "innovations whose NIS is tested against its chi-square bounds"));
  r.define(ParameterSpec::real("slam.consistency_probability", ConsistencyMonitorOptions{}.probability, "", 0.6, 0.999999,
                               "consistency check: the window's NIS beyond this chi-square quantile (or below "
                               "the opposite one) calls the filter overconfident (pessimistic)"));
  r.define(ParameterSpec::flag("slam.consistency_recovery", EkfSlamOptions{}.consistency_recovery,
                               "an overconfident filter widens its pose uncertainty by the ratio of the "
                               "window's NIS to its degrees of freedom, and the window restarts"));
  r.define(ParameterSpec::real("slam.initial_position_sigma_m", d.initial_position_sigma_m, "m",
                               1e-6, 100.0, "uncertainty of the start position"));
  r.define(ParameterSpec::real("slam.initial_heading_sigma_rad", d.initial_heading_sigma_rad, "rad",
                               1e-6, 3.2, "uncertainty of the start heading"));

  const OdometryNoise n;
  r.define(ParameterSpec::real("motion.translation_per_sqrt_m", n.translation_per_sqrt_m, "m/sqrt(m)",
                               0.0, 10.0, "odometry translation error after 1 m travelled (random walk)"));
  r.define(ParameterSpec::real("motion.translation_per_sqrt_rad", n.translation_per_sqrt_rad,
                               "m/sqrt(rad)", 0.0, 10.0, "odometry translation error after 1 rad turned"));
  r.define(ParameterSpec::real("motion.rotation_per_sqrt_rad", n.rotation_per_sqrt_rad, "rad/sqrt(rad)",
                               0.0, 10.0, "odometry rotation error after 1 rad turned (random walk)"));
  r.define(ParameterSpec::real("motion.rotation_per_sqrt_m", n.rotation_per_sqrt_m, "rad/sqrt(m)", 0.0,
                               10.0, "odometry rotation error after 1 m travelled"));
  r.define(ParameterSpec::real("motion.translation_per_sqrt_s", n.translation_per_sqrt_s, "m/sqrt(s)",
                               0.0, 10.0, "translation random walk (slip, lag) per square-root second"));
  r.define(ParameterSpec::real("motion.rotation_per_sqrt_s", n.rotation_per_sqrt_s, "rad/sqrt(s)", 0.0,
                               10.0, "rotation random walk per square-root second"));
  r.define(ParameterSpec::real("motion.vo_scale_per_sqrt_m", n.vo_scale_per_sqrt_m, "m/sqrt(m)", 0.0, 10.0,
                               "visual odometry's scale error along the motion after 1 m travelled (random walk: "
                               "relative scale error times the root of the distance it holds over)"));

  r.define(ParameterSpec::real("motion.velocity_delay_s", d.velocity_delay_s, "s", 0.0, 10.0,
                               "odom_vw velocities take effect this long after their time stamp "
                               "(actuator lag of commanded velocities; 0 for measured ones)"));
  r.define(ParameterSpec::real("motion.velocity_timing_sigma_s", d.velocity_timing_sigma_s, "s", 0.0, 10.0,
                               "uncertainty of when an odom_vw velocity change takes effect (one sigma): "
                               "each change adds the motion error of this timing error"));

  defineAssociationParameters(r, "ekf");
  const LandmarkLifecycleOptions l;
  r.define(ParameterSpec::flag("ekf.first_estimate_jacobians", EkfSlamOptions{}.first_estimate_jacobians,
                               "Jacobians at the predicted pose and each landmark's first estimate "
                               "(first-estimates EKF): keeps the global heading unobservable, so the "
                               "filter does not grow overconfident in it"));
  r.define(ParameterSpec::integer("ekf.confirm_sightings", l.confirm_sightings, "", 1, 100,
                                  "sightings that make a new landmark permanent"));
  r.define(ParameterSpec::real("ekf.tentative_timeout_s", l.tentative_timeout_s, "s", 0.1, 3600.0,
                               "a tentative landmark not seen again for this long is dropped"));
  r.define(ParameterSpec::integer("ekf.max_landmarks", l.max_landmarks, "", 1, 5000,
                                  "landmarks the map holds at most; sightings that would add more are refused "
                                  "(the covariance grows with its square: 5000 is 800 MB)"));
  defineFastSlamParameters(r);
  defineScanMatchParameters(r);
}

SlamRunOptions slamRunOptionsFrom(const ParameterRegistry& r) {
  SlamRunOptions o;
  o.filter = r.text("slam.filter");
  const std::string compass_use = r.text("slam.compass_use");
  o.compass_use = compass_use == "control"       ? CompassUse::kControl
                  : compass_use == "measurement" ? CompassUse::kMeasurement
                                                 : CompassUse::kAuto;
  o.compass_sigma_rad = r.real("slam.compass_sigma_rad");
  o.compass_window_s = r.real("slam.compass_window_s");
  o.compass_shared_sigma_rad = r.real("slam.compass_shared_sigma_rad");
  o.compass_shared_time_s = r.real("slam.compass_shared_time_s");
  o.compass_gate_probability = r.real("slam.compass_gate_probability");
  o.range_sigma_m = r.real("slam.range_sigma_m");
  o.range_sigma_per_m = r.real("slam.range_sigma_per_m");
  o.bearing_sigma_rad = r.real("slam.bearing_sigma_rad");
  o.corner_position_sigma_m = r.real("slam.corner_position_sigma_m");
  o.rangefinder_range_error_per_m = r.real("slam.rangefinder_range_error_per_m");
  o.scan_update_interval_s = r.real("slam.scan_update_interval_s");
  o.initial_position_sigma_m = r.real("slam.initial_position_sigma_m");
  o.initial_heading_sigma_rad = r.real("slam.initial_heading_sigma_rad");
  o.odometry.translation_per_sqrt_m = r.real("motion.translation_per_sqrt_m");
  o.odometry.translation_per_sqrt_rad = r.real("motion.translation_per_sqrt_rad");
  o.odometry.rotation_per_sqrt_rad = r.real("motion.rotation_per_sqrt_rad");
  o.odometry.rotation_per_sqrt_m = r.real("motion.rotation_per_sqrt_m");
  o.odometry.translation_per_sqrt_s = r.real("motion.translation_per_sqrt_s");
  o.odometry.rotation_per_sqrt_s = r.real("motion.rotation_per_sqrt_s");
  o.odometry.vo_scale_per_sqrt_m = r.real("motion.vo_scale_per_sqrt_m");
  o.velocity_delay_s = r.real("motion.velocity_delay_s");
  o.velocity_timing_sigma_s = r.real("motion.velocity_timing_sigma_s");
  o.scan_matching = r.flag("slam.scan_matching");
  o.scan_matcher = scanMatcherOptionsFrom(r);
  o.ekf.association = associationOptionsFrom(r, "ekf");
  o.ekf.lifecycle.confirm_sightings = static_cast<int>(r.integer("ekf.confirm_sightings"));
  o.ekf.first_estimate_jacobians = r.flag("ekf.first_estimate_jacobians");
  o.ekf.lifecycle.tentative_timeout_s = r.real("ekf.tentative_timeout_s");
  o.ekf.lifecycle.max_landmarks = static_cast<int>(r.integer("ekf.max_landmarks"));
  o.max_observations_per_set = static_cast<int>(r.integer("slam.max_observations_per_set"));
  o.fastslam = fastSlamOptionsFrom(r);
  ConsistencyMonitorOptions consistency;
  consistency.window_dof = static_cast<int>(r.integer("slam.consistency_window_dof"));
  consistency.probability = r.real("slam.consistency_probability");
  o.ekf.consistency = o.fastslam.consistency = consistency;
  o.ekf.consistency_recovery = o.fastslam.consistency_recovery = r.flag("slam.consistency_recovery");
  o.feature_profile = fixedFeatureProfile(r);
  o.rangefinder_features = featureOptionsFrom(r, FeatureProfile::kRangefinder);
  o.dense_features = featureOptionsFrom(r, FeatureProfile::kDense);
  o.check();
  return o;
}

}  // namespace tankside::core
