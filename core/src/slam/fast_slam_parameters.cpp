#include "tankside/core/slam/fast_slam_parameters.h"

#include "tankside/core/slam/slam_parameters.h"

namespace tankside::core {

void defineFastSlamParameters(ParameterRegistry& r) {
  const FastSlamOptions d;
  r.define(ParameterSpec::integer("fastslam.particles", d.particles, "", 1, 100000,
                                  "number of particles (pose hypotheses, each with its own map)"));
  r.define(ParameterSpec::real("fastslam.resample_threshold", d.resample_threshold, "", 0.0, 1.0,
                               "resample when the effective sample size falls below this fraction of the particles"));
  r.define(ParameterSpec::integer("fastslam.seed", static_cast<std::int64_t>(d.seed), "", 0, 9.0e15,
                                  "random seed: the same seed gives the same run, whatever the thread count"));
  r.define(ParameterSpec::integer("fastslam.threads", d.threads, "", 1, 64,
                                  "threads for the per-particle loops (does not change the result)"));
  r.define(ParameterSpec::real("fastslam.new_landmark_nis", d.new_landmark_nis, "", 0.1, 1000.0,
                               "a sighting matched to no landmark weighs as much as a match at this "
                               "normalised innovation squared"));
  r.define(ParameterSpec::real("fastslam.velocity_lag_sigma_s", d.velocity_lag_sigma_s, "s", 0.0, 10.0,
                               "spread of the particles' actuator lags (one sigma, around 0): the filter "
                               "estimates how late odom_vw velocity changes take effect; 0 estimates none"));
  r.define(ParameterSpec::integer("fastslam.motion_noise_dof", d.motion_noise_dof, "", 3, 1000,
                                  "odometry noise drawn as a Student-t of the motion model's covariance with "
                                  "this many degrees of freedom (3 or more: fewer has no variance); 0: Gaussian")
               .withSentinel(0));
  defineAssociationParameters(r, "fastslam");
  r.define(ParameterSpec::integer("fastslam.confirm_sightings", d.lifecycle.confirm_sightings, "", 1, 100,
                                  "sightings that make a new landmark permanent"));
  r.define(ParameterSpec::real("fastslam.tentative_timeout_s", d.lifecycle.tentative_timeout_s, "s", 0.1, 3600.0,
                               "a tentative landmark not seen again for this long is dropped"));
  r.define(ParameterSpec::integer("fastslam.max_landmarks", d.lifecycle.max_landmarks, "", 1, 100000,
                                  "landmarks a particle's map holds at most; sightings that would add more are "
                                  "refused"));
}

FastSlamOptions fastSlamOptionsFrom(const ParameterRegistry& r) {
  FastSlamOptions o;
  o.particles = static_cast<int>(r.integer("fastslam.particles"));
  o.resample_threshold = r.real("fastslam.resample_threshold");
  o.seed = static_cast<std::uint64_t>(r.integer("fastslam.seed"));
  o.threads = static_cast<int>(r.integer("fastslam.threads"));
  o.new_landmark_nis = r.real("fastslam.new_landmark_nis");
  o.velocity_lag_sigma_s = r.real("fastslam.velocity_lag_sigma_s");
  o.motion_noise_dof = static_cast<int>(r.integer("fastslam.motion_noise_dof"));
  o.association = associationOptionsFrom(r, "fastslam");
  o.lifecycle.confirm_sightings = static_cast<int>(r.integer("fastslam.confirm_sightings"));
  o.lifecycle.tentative_timeout_s = r.real("fastslam.tentative_timeout_s");
  o.lifecycle.max_landmarks = static_cast<int>(r.integer("fastslam.max_landmarks"));
  o.check();
  return o;
}

}  // namespace tankside::core
