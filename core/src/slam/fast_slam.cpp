#include "tankside/core/slam/fast_slam.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "tankside/core/model/angle.h"
#include "tankside/core/slam/particle_association.h"
#include "tankside/core/slam/particle_loop.h"
#include "tankside/core/slam/particle_random.h"
#include "tankside/core/slam/range_bearing_model.h"
#include "tankside/core/slam/resampling.h"
#include "tankside/core/slam/slam_parameters.h"

namespace tankside::core {

namespace {

// Motion is sampled into the particles only when a measurement needs them (or this much
// heading uncertainty has piled up, beyond which composing increments to first order would
// misrepresent the spread); between measurements odometry at a high rate costs O(1).
constexpr double kMaxPendingHeadingSigma = 0.05;  // rad

// The resampling draw has its own stream, apart from every particle's.
constexpr std::uint64_t kResampleStream = ~0ULL;
// Streams of the widening draws: particle p draws from stream kWidenStreamBase - p.
constexpr std::uint64_t kWidenStreamBase = ~0ULL - 1;

// The candidate search reaches twice the linearised gate distance: the bound is exact only
// for a linear measurement, and a few extra candidates cost far less than a missed match.
constexpr double kCandidateSafety = 2.0;

void requirePositive(const Observation& o) {
  if (!(o.covariance(0, 0) > 0.0) || !(o.covariance(1, 1) > 0.0) || !o.covariance.allFinite() ||
      !o.range_bearing.allFinite()) {
    throw std::invalid_argument("observation covariance must be positive definite and the sighting finite");
  }
}

}  // namespace

void FastSlamOptions::check() const {
  const ParameterRegistry& specs = slamParameterCatalogue();
  requireParameterValue(specs, "fastslam.particles", particles);
  requireParameterValue(specs, "fastslam.resample_threshold", resample_threshold);
  requireParameterValue(specs, "fastslam.threads", threads);
  requireParameterValue(specs, "fastslam.new_landmark_nis", new_landmark_nis);
  requireParameterValue(specs, "fastslam.velocity_lag_sigma_s", velocity_lag_sigma_s);
  requireParameterValue(specs, "fastslam.motion_noise_dof", motion_noise_dof);
  association.check("fastslam");
  lifecycle.check("fastslam");
  consistency.check();
}

FastSlam::FastSlam(const FastSlamOptions& options, const Pose2& initial_pose, const Eigen::Matrix3d& initial_covariance)
    : options_(options), gates_((options.check(), options.association)), monitor_(options.consistency) {
  if (!initial_covariance.allFinite()) throw std::invalid_argument("initial pose covariance is not finite");
  known_ids_ = options_.association.method == AssociationMethod::kKnownIds;
  candidate_scale_ = kCandidateSafety * std::sqrt(gates_.newLandmark());
  const Eigen::Matrix3d root = covarianceSqrt(initial_covariance);
  const auto n = static_cast<std::size_t>(options_.particles);
  particles_.resize(n);
  const double uniform = -std::log(static_cast<double>(n));
  for (std::size_t p = 0; p < n; ++p) {
    ParticleRandom random(options_.seed, 0, p);
    const Eigen::Vector3d e = random.normal3(root);
    particles_[p].world_from_body = Pose2(initial_pose.x() + e.x(), initial_pose.y() + e.y(), initial_pose.theta() + e.z());
    particles_[p].log_weight = uniform;
    if (options_.velocity_lag_sigma_s > 0.0) particles_[p].velocity_lag_s = options_.velocity_lag_sigma_s * random.normal();
  }
  step_ = 1;
  ess_ = static_cast<double>(n);
  updateSummary();
}

void FastSlam::predict(const PoseIncrement& increment) {
  if (!pending_) {
    pending_ = increment;
  } else {
    // Composed to first order, as the EKF propagates it: exact for the mean, and for the
    // covariance as long as the pending heading uncertainty is small (checked below).
    Eigen::Matrix3d J_pending;
    Eigen::Matrix3d J_increment;
    const Pose2 composed = pending_->delta.compose(increment.delta, &J_pending, &J_increment);
    pending_->covariance = J_pending * pending_->covariance * J_pending.transpose() +
                           J_increment * increment.covariance * J_increment.transpose();
    pending_->lag_error_per_s += perturbationAtStart(pending_->delta, increment.lag_error_per_s);
    pending_->delta = composed;
  }
  if (pending_->covariance(2, 2) > kMaxPendingHeadingSigma * kMaxPendingHeadingSigma) {
    applyPendingMotion();
    return;
  }
  // Until the particles are moved, the summary is the sampled set's moved by the motion.
  Eigen::Matrix3d G;
  Eigen::Matrix3d V;
  mean_ = sampled_mean_.compose(pending_->delta, &G, &V);
  covariance_ = G * sampled_covariance_ * G.transpose() + V * pending_->covariance * V.transpose();
}

void FastSlam::applyPendingMotion() {
  if (!pending_) return;
  const PoseIncrement increment = *pending_;
  pending_.reset();
  const Eigen::Matrix3d root = covarianceSqrt(increment.covariance);
  const std::uint64_t step = step_++;
  const Pose2& delta = increment.delta;
  const bool lagged = !increment.lag_error_per_s.isZero();
  forEachParticleChunk(options_.particles, options_.threads, [&](int begin, int end) {
    for (int p = begin; p < end; ++p) {
      ParticleRandom random(options_.seed, step, static_cast<std::uint64_t>(p));
      Eigen::Vector3d e = random.normal3(root);  // eq. 39: the control with sampled noise
      if (options_.motion_noise_dof > 0) e *= random.studentScale(options_.motion_noise_dof);
      Particle& particle = particles_[static_cast<std::size_t>(p)];
      const Pose2 moved(delta.x() + e.x(), delta.y() + e.y(), delta.theta() + e.z());
      if (lagged && particle.velocity_lag_s != 0.0) {
        const Eigen::Vector3d lag = particle.velocity_lag_s * increment.lag_error_per_s;
        particle.world_from_body = particle.world_from_body * Pose2(lag.x(), lag.y(), lag.z()) * moved;
      } else {
        particle.world_from_body = particle.world_from_body * moved;
      }
    }
  });
  updateSummary();
}

void FastSlam::predictWithAbsoluteHeading(const Eigen::Vector2d& translation_m,
                                          const Eigen::Matrix2d& translation_covariance_m2, double heading_rad,
                                          double heading_sigma_rad) {
  applyPendingMotion();
  if (!(heading_sigma_rad >= 0.0) || !std::isfinite(heading_rad)) {
    throw std::invalid_argument("heading " + std::to_string(heading_rad) + " / sigma " +
                                std::to_string(heading_sigma_rad) + " must be finite, sigma >= 0");
  }
  const Eigen::Matrix2d root = covarianceSqrt(translation_covariance_m2);
  const std::uint64_t step = step_++;
  forEachParticleChunk(options_.particles, options_.threads, [&](int begin, int end) {
    for (int p = begin; p < end; ++p) {
      ParticleRandom random(options_.seed, step, static_cast<std::uint64_t>(p));
      const Eigen::Vector2d translation = translation_m + random.normal2(root);
      const double heading = heading_rad + heading_sigma_rad * random.normal();
      Particle& particle = particles_[static_cast<std::size_t>(p)];
      particle.world_from_body = core::predictWithAbsoluteHeading(particle.world_from_body, translation,
                                                                  Eigen::Matrix2d::Zero(), heading, 0.0);
    }
  });
  updateSummary();
}

void FastSlam::correctHeading(double heading_rad, double sigma_rad) {
  if (!(sigma_rad > 0.0) || !std::isfinite(heading_rad)) throw std::invalid_argument("heading sigma must be > 0");
  applyPendingMotion();
  for (Particle& particle : particles_) {
    const double z = wrapAngle(heading_rad - particle.world_from_body.theta()) / sigma_rad;
    particle.log_weight += -0.5 * z * z;
  }
  normaliseWeights();
  resampleIfDegenerate();
}

double FastSlam::unmatchedLogLikelihood(const Observation& o) const {
  const double det = o.covariance.determinant();
  return -0.5 * options_.new_landmark_nis - 0.5 * std::log(4.0 * kPi * kPi * det);
}

std::vector<std::vector<int>> FastSlam::candidateSlots(const std::vector<Observation>& observations) const {
  std::vector<std::vector<int>> slots(observations.size());
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const Observation& o = observations[i];
    if (known_ids_) {
      if (!o.known_id) continue;
      const auto it = slot_of_id_.find(*o.known_id);
      if (it != slot_of_id_.end()) slots[i].push_back(it->second);
      continue;
    }
    const double min_radius_m =
        options_.association.method == AssociationMethod::kNearest ? options_.association.gate_m : 0.0;
    Eigen::AlignedBox2d observed;
    for (const Particle& particle : particles_) {
      observed.extend(landmarkFromRangeBearing(particle.world_from_body, o.range_bearing));
    }
    // The spread of a sighting in the world does not depend on the heading it is seen from.
    Eigen::Matrix2d Fz;
    landmarkFromRangeBearing(Pose2(), o.range_bearing, nullptr, &Fz);
    const double variance_m2 = largestEigenvalue(Fz * o.covariance * Fz.transpose());
    slots[i] = index_.near(observed, candidate_scale_, variance_m2, min_radius_m);  // ascending
  }
  return slots;
}

int FastSlam::slotForNewLandmark(const Observation& o) {
  const bool use_known = known_ids_ && o.known_id.has_value();
  if (use_known) {
    const auto it = slot_of_id_.find(*o.known_id);
    if (it != slot_of_id_.end()) return it->second;
  }
  const int slot = static_cast<int>(slot_ids_.size());
  const int id = use_known ? *o.known_id : next_id_++;
  slot_ids_.push_back(id);
  if (use_known) slot_of_id_[id] = slot;
  return slot;
}

void FastSlam::applyObservations(Particle& particle, const std::vector<Observation>& observations,
                                 const int* decisions, const ParticleLandmark* const* matched,
                                 const std::vector<int>& new_slots, Stamp stamp, std::vector<int>& dropped) const {
  double log_weight = 0.0;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const Observation& o = observations[i];
    if (decisions[i] == kRejected) {
      log_weight += unmatchedLogLikelihood(o);
      continue;
    }
    const int slot = decisions[i] >= 0 ? decisions[i] : new_slots[i];
    // The landmark association found, unless an earlier sighting of this set changed it.
    bool changed = false;
    for (std::size_t k = 0; k < i && !changed; ++k) {
      changed = (decisions[k] >= 0 ? decisions[k] : new_slots[k]) == slot && decisions[k] != kRejected;
    }
    const ParticleLandmark* existing = matched[i] != nullptr && !changed ? matched[i] : particle.landmarks.find(slot);
    if (existing != nullptr) {
      // A match (or a set that names one new known id twice: the second is a match).
      ParticleLandmark landmark = *existing;
      const LandmarkInnovation innovation = landmarkInnovation(particle.world_from_body, landmark, o);
      log_weight += innovationLogLikelihood(innovation);  // eqs. 52-53
      updateLandmark(landmark, innovation, o);
      recordSighting(landmark.record, stamp, options_.lifecycle);
      particle.landmarks.set(slot, std::move(landmark));
    } else {
      ParticleLandmark landmark = initialiseLandmark(particle.world_from_body, o);
      landmark.record.id = slot_ids_[static_cast<std::size_t>(slot)];
      landmark.record.first_seen = stamp;
      recordSighting(landmark.record, stamp, options_.lifecycle);
      if (!known_ids_ && !landmark.record.permanent) particle.tentative_slots.push_back(slot);
      particle.landmarks.set(slot, std::move(landmark));
      log_weight += unmatchedLogLikelihood(o);
    }
  }
  particle.log_weight += log_weight;
  // Known ids are trusted to be real landmarks; only self-made ones can be spurious.
  if (!known_ids_) ageLandmarks(particle, stamp, dropped);
}

void FastSlam::ageLandmarks(Particle& particle, Stamp stamp, std::vector<int>& dropped) const {
  std::vector<int>& tentative = particle.tentative_slots;
  std::size_t kept = 0;
  for (const int slot : tentative) {
    const ParticleLandmark* landmark = particle.landmarks.find(slot);
    if (landmark == nullptr || landmark->record.permanent) continue;
    if (shouldDrop(landmark->record, stamp, options_.lifecycle)) {
      particle.landmarks.erase(slot);
      dropped.push_back(slot);
      continue;
    }
    tentative[kept++] = slot;
  }
  tentative.resize(kept);
}

CorrectionReport FastSlam::correct(const std::vector<Observation>& observations, Stamp stamp) {
  for (const Observation& o : observations) requirePositive(o);
  applyPendingMotion();
  const int n = options_.particles;
  const std::size_t m = observations.size();
  CorrectionReport report;
  report.landmark_ids.assign(m, -1);
  std::vector<std::vector<int>> dropped(static_cast<std::size_t>(n));

  // Association, per particle, on the landmarks that can be near a sighting.
  decisions_.assign(static_cast<std::size_t>(n) * m, kRejected);
  matched_.assign(static_cast<std::size_t>(n) * m, nullptr);
  budget_exhausted_.assign(static_cast<std::size_t>(n), 0);
  limit_refused_.assign(static_cast<std::size_t>(n) * m, 0);
  const AssociationCandidates candidates(candidateSlots(observations));
  if (m > 0) {
    forEachParticleChunk(n, options_.threads, [&](int begin, int end) {
      for (int p = begin; p < end; ++p) {
        const Particle& particle = particles_[static_cast<std::size_t>(p)];
        const ParticleAssociationModel model(particle, candidates, slot_of_id_);
        AssociationStats stats;
        const std::vector<int> decided = associate(model, observations, options_.association, gates_, &stats);
        budget_exhausted_[static_cast<std::size_t>(p)] = stats.budget_exhausted ? 1 : 0;
        int room = options_.lifecycle.max_landmarks - particle.landmarks.size();
        for (std::size_t i = 0; i < m; ++i) {
          const std::size_t at = static_cast<std::size_t>(p) * m + i;
          decisions_[at] = decided[i] >= 0 ? model.filterSlot(decided[i]) : decided[i];
          matched_[at] = decided[i] >= 0 ? model.landmarkAt(decided[i]) : nullptr;
          if (decided[i] == kNewLandmark && room-- <= 0) {  // the particle's map is full
            decisions_[at] = kRejected;
            limit_refused_[at] = 1;
          }
        }
      }
    });
    if (std::find(budget_exhausted_.begin(), budget_exhausted_.end(), 1) != budget_exhausted_.end()) {
      report.association_budget_exhausted = true;
    }
    cloudNis(observations, report);
  }
  // One slot per sighting that some particle calls new, so that slot s means the same
  // landmark hypothesis in every particle; allocated here, in observation order.
  std::vector<int> new_slots(m, -1);
  for (std::size_t i = 0; i < m; ++i) {
    for (int p = 0; p < n; ++p) {
      if (decisions_[static_cast<std::size_t>(p) * m + i] == kNewLandmark) {
        new_slots[i] = slotForNewLandmark(observations[i]);
        break;
      }
    }
  }
  forEachParticleChunk(n, options_.threads, [&](int begin, int end) {
    for (int p = begin; p < end; ++p) {
      const std::size_t row = static_cast<std::size_t>(p) * m;
      applyObservations(particles_[static_cast<std::size_t>(p)], observations, decisions_.data() + row,
                        matched_.data() + row, new_slots, stamp, dropped[static_cast<std::size_t>(p)]);
    }
  });

  std::vector<char> dirty(slot_ids_.size(), 0);
  for (const int d : decisions_) {
    if (d >= 0) dirty[static_cast<std::size_t>(d)] = 1;
  }
  for (const int s : new_slots) {
    if (s >= 0) dirty[static_cast<std::size_t>(s)] = 1;
  }
  for (const auto& slots : dropped) {
    for (const int s : slots) dirty[static_cast<std::size_t>(s)] = 1;
  }
  std::vector<int> dirty_slots;
  for (std::size_t s = 0; s < dirty.size(); ++s) {
    if (dirty[s] != 0) dirty_slots.push_back(static_cast<int>(s));
  }
  index_.refresh(dirty_slots, particles_);

  normaliseWeights();
  const int* best = decisions_.data() + static_cast<std::size_t>(best_) * m;
  for (std::size_t i = 0; i < m; ++i) {
    if (best[i] == kRejected) {
      ++report.rejected;
      if (limit_refused_[static_cast<std::size_t>(best_) * m + i] != 0) ++report.refused_at_landmark_limit;
      continue;
    }
    const int slot = best[i] >= 0 ? best[i] : new_slots[i];
    (best[i] >= 0 ? report.updated : report.added) += 1;
    report.landmark_ids[i] = slot_ids_[static_cast<std::size_t>(slot)];
  }
  resampleIfDegenerate();
  if (monitor_.add(report.nis, report.nis_dof) == ConsistencyState::kOverconfident && options_.consistency_recovery) {
    widenPoseUncertainty(monitor_.ratio());
    monitor_.countRecovery();
    monitor_.restart();
  }
  return report;
}

void FastSlam::cloudNis(const std::vector<Observation>& observations, CorrectionReport& report) const {
  const std::size_t m = observations.size();
  const int* reference = decisions_.data() + static_cast<std::size_t>(best_) * m;
  std::vector<std::size_t> paired;
  for (std::size_t i = 0; i < m; ++i) {
    if (reference[i] >= 0) paired.push_back(i);
  }
  if (paired.empty()) return;
  const auto d = static_cast<Eigen::Index>(2 * paired.size());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(d);
  Eigen::MatrixXd second = Eigen::MatrixXd::Zero(d, d);
  Eigen::VectorXd nu(d);
  double total = 0.0;
  std::vector<Eigen::Matrix2d> S(paired.size());
  for (std::size_t p = 0; p < particles_.size(); ++p) {
    const Particle& particle = particles_[p];
    bool holds_all = true;
    for (std::size_t a = 0; a < paired.size() && holds_all; ++a) {
      const std::size_t i = paired[a];
      const int slot = reference[i];
      const std::size_t at = p * m + i;
      const ParticleLandmark* landmark = decisions_[at] == slot ? matched_[at] : particle.landmarks.find(slot);
      if (landmark == nullptr) {
        holds_all = false;
        break;
      }
      const LandmarkInnovation in = landmarkInnovation(particle.world_from_body, *landmark, observations[i]);
      nu.segment<2>(2 * static_cast<Eigen::Index>(a)) = in.nu;
      S[a] = in.S;
    }
    if (!holds_all) continue;
    const double w = std::exp(particle.log_weight);
    mean += w * nu;
    second.noalias() += w * nu * nu.transpose();
    for (std::size_t a = 0; a < paired.size(); ++a) {
      second.block<2, 2>(2 * static_cast<Eigen::Index>(a), 2 * static_cast<Eigen::Index>(a)) += w * S[a];
    }
    total += w;
  }
  if (!(total > 0.0)) return;
  mean /= total;
  const Eigen::MatrixXd covariance = second / total - mean * mean.transpose();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(covariance);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return;
  report.nis = mean.dot(ldlt.solve(mean));
  report.nis_dof = static_cast<int>(d);
}

void FastSlam::widenPoseUncertainty(double factor) {
  if (!(factor >= 1.0) || !std::isfinite(factor)) throw std::invalid_argument("widening factor must be >= 1");
  applyPendingMotion();
  updateSummary();
  const Eigen::Matrix3d added = (factor - 1.0) * covariance_;
  const Eigen::Matrix3d root = covarianceSqrt(added);
  const std::uint64_t step = step_++;
  forEachParticleChunk(options_.particles, options_.threads, [&](int begin, int end) {
    for (int p = begin; p < end; ++p) {
      ParticleRandom random(options_.seed, step, kWidenStreamBase - static_cast<std::uint64_t>(p));
      Particle& particle = particles_[static_cast<std::size_t>(p)];
      const Eigen::Vector3d draw = random.normal3(root);
      const Pose2& q = particle.world_from_body;
      particle.world_from_body = Pose2(q.x() + draw.x(), q.y() + draw.y(), wrapAngle(q.theta() + draw.z()));
    }
  });
  updateSummary();
}

void FastSlam::normaliseWeights() {
  std::vector<double> log_weights = logWeights();
  normaliseLogWeights(log_weights);
  best_ = 0;
  for (std::size_t p = 0; p < particles_.size(); ++p) {
    particles_[p].log_weight = log_weights[p];
    if (log_weights[p] > log_weights[static_cast<std::size_t>(best_)]) best_ = static_cast<int>(p);
  }
  ess_ = core::effectiveSampleSize(log_weights);
}

void FastSlam::resampleIfDegenerate() {
  // The summary comes from the weighted set: resampling only adds noise to the same
  // distribution and, when few particles carry the weight, leaves copies with no spread.
  updateSummary();
  if (ess_ < options_.resample_threshold * static_cast<double>(particles_.size())) resample();
}

void FastSlam::resample() {
  applyPendingMotion();
  ParticleRandom random(options_.seed, step_++, kResampleStream);
  const std::vector<int> ancestors = lowVarianceResample(logWeights(), random.uniform());
  std::vector<Particle> next;
  next.reserve(particles_.size());
  int new_best = -1;
  const double uniform = -std::log(static_cast<double>(particles_.size()));
  for (std::size_t m = 0; m < ancestors.size(); ++m) {
    next.push_back(particles_[static_cast<std::size_t>(ancestors[m])]);  // shares the map's tree
    next.back().log_weight = uniform;
    if (new_best < 0 && ancestors[m] == best_) new_best = static_cast<int>(m);
  }
  particles_.swap(next);
  // The best particle has weight >= 1/N, so low-variance resampling always keeps a copy.
  best_ = std::max(new_best, 0);
  ++resamplings_;
}

std::vector<double> FastSlam::logWeights() const {
  std::vector<double> log_weights(particles_.size());
  for (std::size_t p = 0; p < particles_.size(); ++p) log_weights[p] = particles_[p].log_weight;
  return log_weights;
}

void FastSlam::updateSummary() {
  double x = 0.0;
  double y = 0.0;
  double c = 0.0;
  double s = 0.0;
  for (const Particle& p : particles_) {
    const double w = std::exp(p.log_weight);
    x += w * p.world_from_body.x();
    y += w * p.world_from_body.y();
    c += w * std::cos(p.world_from_body.theta());
    s += w * std::sin(p.world_from_body.theta());
  }
  const double heading = (c == 0.0 && s == 0.0) ? 0.0 : std::atan2(s, c);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Particle& p : particles_) {
    const Eigen::Vector3d d(p.world_from_body.x() - x, p.world_from_body.y() - y,
                            wrapAngle(p.world_from_body.theta() - heading));
    covariance += std::exp(p.log_weight) * d * d.transpose();
  }
  mean_ = Pose2(x, y, heading);
  covariance_ = 0.5 * (covariance + covariance.transpose());
  sampled_mean_ = mean_;
  sampled_covariance_ = covariance_;
}

double FastSlam::meanVelocityLag() const {
  double lag = 0.0;
  for (const Particle& p : particles_) lag += std::exp(p.log_weight) * p.velocity_lag_s;
  return lag;
}

int FastSlam::landmarkCount() const { return particles_[static_cast<std::size_t>(best_)].landmarks.size(); }

void FastSlam::fillSnapshot(Snapshot& snapshot) const {
  snapshot.consistency.state = consistencyStateName(monitor_.state());
  snapshot.consistency.nis_ratio = monitor_.ratio();
  snapshot.consistency.upper_ratio = monitor_.upperRatio();
  snapshot.consistency.recoveries = monitor_.counts().recoveries;
  snapshot.filter = "fastslam";
  snapshot.world_from_body = mean_;
  snapshot.pose_covariance = covariance_;
  snapshot.landmarks.clear();
  const Particle& best = particles_[static_cast<std::size_t>(best_)];
  snapshot.landmarks.reserve(static_cast<std::size_t>(best.landmarks.size()));
  best.landmarks.forEach([&](int, const ParticleLandmark& l) {
    snapshot.landmarks.push_back({l.record.id, l.mean_m, l.covariance_m2, l.record.sightings, l.record.permanent});
  });
  snapshot.particles.clear();
  snapshot.particles.reserve(particles_.size());
  // Motion not yet sampled moves every particle by its mean.
  const Pose2 pending = pending_ ? pending_->delta : Pose2();
  for (const Particle& p : particles_) snapshot.particles.push_back({p.world_from_body * pending, std::exp(p.log_weight)});
  snapshot.diagnostics.effective_sample_size = ess_;
}

}  // namespace tankside::core
