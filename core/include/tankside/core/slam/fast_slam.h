#pragma once
// FastSLAM 1.0 with point landmarks (seed paper section 6, eqs. 35-55).
//
// A Rao-Blackwellised particle filter: each particle samples its pose from the motion model
// (eq. 39) and keeps one 2x2 EKF per landmark (eqs. 43-46, 54-55); the importance weight is
// the likelihood of the observations under the particle's map (eqs. 52-53), kept in log space.
// Done the way that scales and reproduces:
//  - landmark maps are persistent trees shared between particles (log-N FastSLAM): resampling
//    copies root pointers, an update copies one root-to-leaf path;
//  - association runs per particle with the same associate() as the EKF, each observation
//    against the few landmarks that can be near it (ParticleLandmarkIndex), with the gates
//    computed once; given the particle's pose its landmarks are independent, so the joint
//    compatibility of a pairing set is the sum of its NIS and needs no joint covariance;
//  - an observation matched to no landmark (new or rejected) weighs as much as a match at NIS
//    `new_landmark_nis` with the observation's own covariance, so calling a sighting new is
//    neither free nor forbidden;
//  - low-variance resampling, only when the effective sample size drops below
//    `resample_threshold` * particles;
//  - every random draw comes from a stream of (seed, step, particle), so a run is identical for
//    a seed whatever the thread count;
//  - odometry noise is heavy-tailed (eq. 39 needs only a noise that can be sampled): a
//    Student-t with `motion_noise_dof` degrees of freedom and the motion model's covariance,
//    for odometry that is mostly better than its average error and now and then far worse
//    (commanded velocities followed late, wheel slip). With Gaussian noise no particle is
//    where such a burst puts the vehicle, and the next sightings leave a handful;
//  - controls are composed (to first order, as in the EKF) and sampled into the particles once,
//    when a measurement or resampling needs them or the pending heading sigma reaches 0.05 rad:
//    odometry at 67 Hz between sightings at 3 Hz does not cost a pass over the particles each.
// World frame, metres and radians throughout.

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/slam/consistency_monitor.h"
#include "tankside/core/slam/data_association.h"
#include "tankside/core/slam/landmark_lifecycle.h"
#include "tankside/core/slam/particle.h"
#include "tankside/core/slam/particle_landmark_index.h"
#include "tankside/core/slam/slam_filter.h"

namespace tankside::core {

struct FastSlamOptions {
  // 1000: the operating point for speed, and on the simulated loop 100 particles lose
  // their diversity to resampling within one loop (mean pose NEES in the hundreds).
  int particles = 1000;
  double resample_threshold = 0.5;  // resample when ESS < this fraction of `particles`
  std::uint64_t seed = 1;
  int threads = 1;                  // per-particle loops; results do not depend on it
  // NIS at which "no landmark" is as likely as a match; 18.42 is the 0.9999 chi-square
  // quantile for 2 dof, the default new-landmark gate of the association.
  double new_landmark_nis = 18.42;
  // Spread (one sigma) of the particles' actuator lags, drawn around 0 at the start: each
  // particle moves by its own lag times the increments' lag_error_per_s, so the filter
  // estimates a lag that commanded velocities (odom_vw) have; 0 estimates none.
  double velocity_lag_sigma_s = 0.0;
  // Degrees of freedom of the Student-t odometry noise, >= 3 so that it has the model's
  // covariance; 0: Gaussian. 4: on the MRCLAM logs (10 seeds x 5 robots x ids / own
  // association) 92 of 100 runs within their limits against 88 Gaussian, robot 1's own
  // association 8/10 against 6/10. At 1000 particles it costs little where odometry really
  // is Gaussian (simulated loop: mean NEES 8.1 against 6.9); with few particles it does
  // (300: 54 against 38).
  int motion_noise_dof = 4;
  AssociationOptions association;
  LandmarkLifecycleOptions lifecycle;
  // The windowed NIS check (consistency_monitor.h) and, when it finds the filter
  // overconfident, recovery: the pose uncertainty widened by the window's NIS per degree of
  // freedom (widenPoseUncertainty), and a new window.
  ConsistencyMonitorOptions consistency;
  bool consistency_recovery = true;

  void check() const;  // throws std::invalid_argument naming the refused value
};

class FastSlam : public SlamFilter {
 public:
  // The particles start spread as N(initial_pose, initial_covariance).
  FastSlam(const FastSlamOptions& options, const Pose2& initial_pose, const Eigen::Matrix3d& initial_covariance);

  const char* name() const override { return "fastslam"; }
  std::unique_ptr<SlamFilter> clone() const override { return std::make_unique<FastSlam>(*this); }
  void predict(const PoseIncrement& increment) override;
  void predictWithAbsoluteHeading(const Eigen::Vector2d& translation_m,
                                  const Eigen::Matrix2d& translation_covariance_m2,
                                  double heading_rad, double heading_sigma_rad) override;
  // Weights the particles by the heading likelihood; resampling is left to the ESS rule.
  void correctHeading(double heading_rad, double sigma_rad) override;
  // The report describes the particle of largest weight.
  CorrectionReport correct(const std::vector<Observation>& observations, Stamp stamp) override;
  // Each particle moves by a draw of the added covariance (factor - 1) times the cloud's.
  void widenPoseUncertainty(double factor) override;

  // The weighted mean (circular for the heading) and covariance of the particles.
  Pose2 pose() const override { return mean_; }
  Eigen::Matrix3d poseCovariance() const override { return covariance_; }
  int landmarkCount() const override;  // of the best particle
  void fillSnapshot(Snapshot& snapshot) const override;
  const ConsistencyMonitor* consistencyMonitor() const override { return &monitor_; }

  // Inspection and lower-level steps (tests, benchmarks). The particles as last sampled:
  // motion predicted since then is applied by the next correction, resampling or
  // applyPendingMotion().
  const std::vector<Particle>& particles() const { return particles_; }
  void applyPendingMotion();
  int bestParticle() const { return best_; }
  // ESS of the weights at the last weighting, before any resampling it caused.
  double effectiveSampleSize() const { return ess_; }
  // The particles' weighted mean velocity lag (s): the filter's estimate of the actuator lag.
  double meanVelocityLag() const;
  std::uint64_t resamplings() const { return resamplings_; }
  // Unconditionally, low-variance. The pose summary stays that of the weighted set before.
  void resample();
  // The landmark id behind a slot.
  int slotId(int slot) const { return slot_ids_[static_cast<std::size_t>(slot)]; }

 private:
  // Per observation, the slots (ascending) that can be inside its gate in some particle.
  std::vector<std::vector<int>> candidateSlots(const std::vector<Observation>& observations) const;
  int slotForNewLandmark(const Observation& observation);
  // `matched`: per observation the landmark association found in this particle (or null).
  void applyObservations(Particle& particle, const std::vector<Observation>& observations, const int* decisions,
                         const ParticleLandmark* const* matched, const std::vector<int>& new_slots, Stamp stamp,
                         std::vector<int>& dropped) const;
  void ageLandmarks(Particle& particle, Stamp stamp, std::vector<int>& dropped) const;
  double unmatchedLogLikelihood(const Observation& observation) const;
  // The NIS of the pairings the best particle made, under the whole cloud's predictive
  // distribution (the weighted mixture of every particle's innovation, moment-matched): the
  // pose spread is in it, so it tests whether the cloud is as wide as its errors.
  void cloudNis(const std::vector<Observation>& observations, CorrectionReport& report) const;
  void normaliseWeights();      // log-sum-exp, ESS, best particle
  void resampleIfDegenerate();  // the ESS rule, then the pose summary
  void updateSummary();
  std::vector<double> logWeights() const;

  FastSlamOptions options_;
  AssociationGates gates_;
  bool known_ids_ = false;
  double candidate_scale_ = 0.0;  // radius of the candidate search in standard deviations
  std::vector<Particle> particles_;
  std::vector<int> slot_ids_;                  // filter slot -> landmark id
  std::unordered_map<int, int> slot_of_id_;    // known ids -> filter slot
  ParticleLandmarkIndex index_;
  std::vector<int> decisions_;                 // particles x observations, scratch
  std::vector<const ParticleLandmark*> matched_;  // the landmarks decisions_ name, scratch
  std::vector<char> budget_exhausted_;         // per particle, scratch
  std::vector<char> limit_refused_;            // particles x observations, scratch
  ConsistencyMonitor monitor_;
  std::uint64_t step_ = 0;                     // counts random-stream uses
  std::uint64_t resamplings_ = 0;
  int next_id_ = 0;
  int best_ = 0;
  double ess_ = 0.0;
  Pose2 mean_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  std::optional<PoseIncrement> pending_;  // composed motion not yet sampled
  Pose2 sampled_mean_;                    // summary of the particles as sampled
  Eigen::Matrix3d sampled_covariance_ = Eigen::Matrix3d::Zero();
};

}  // namespace tankside::core
