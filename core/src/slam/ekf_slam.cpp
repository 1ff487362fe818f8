#include "tankside/core/slam/ekf_slam.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "tankside/core/model/angle.h"
#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::core {

namespace {

// Rounding makes the rank-4 updates drift from exact symmetry by about 1e-16 relative per
// update; re-symmetrising this often keeps it there at a negligible amortised cost.
constexpr std::uint64_t kSymmetriseEvery = 64;

void requirePositive(const Eigen::Matrix2d& covariance) {
  if (!(covariance(0, 0) > 0.0) || !(covariance(1, 1) > 0.0) || !covariance.allFinite()) {
    throw std::invalid_argument("observation covariance must be positive definite");
  }
}

}  // namespace

void EkfSlamOptions::check() const {
  association.check("ekf");
  lifecycle.check("ekf");
  consistency.check();
}

EkfSlam::EkfSlam(const EkfSlamOptions& options, const Pose2& initial_pose,
                 const Eigen::Matrix3d& initial_covariance)
    : options_(options), gates_((options.check(), options.association)), monitor_(options.consistency) {
  if (!initial_covariance.allFinite()) throw std::invalid_argument("initial pose covariance is not finite");
  reserve(3 + 2 * 32);
  x_.head<3>() = initial_pose.vector();
  predicted_pose_ = initial_pose.vector();
  P_.topLeftCorner<3, 3>() = 0.5 * (initial_covariance + initial_covariance.transpose());
}

void EkfSlam::reserve(Eigen::Index dimension) {
  if (P_.rows() >= dimension) return;
  // Doubling, but never beyond the largest map the options allow.
  const Eigen::Index largest = 3 + 2 * static_cast<Eigen::Index>(options_.lifecycle.max_landmarks);
  const Eigen::Index capacity = std::max<Eigen::Index>(dimension, std::min(2 * P_.rows(), largest));
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(capacity, capacity);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(capacity);
  if (P_.rows() > 0) {
    P.topLeftCorner(dim_, dim_) = P_.topLeftCorner(dim_, dim_);
    x.head(dim_) = x_.head(dim_);
  }
  P_.swap(P);
  x_.swap(x);
}

Pose2 EkfSlam::pose() const { return Pose2(x_(0), x_(1), x_(2)); }

Eigen::Matrix3d EkfSlam::poseCovariance() const { return P_.topLeftCorner<3, 3>(); }

Eigen::Vector2d EkfSlam::landmarkPosition(int slot) const { return x_.segment<2>(3 + 2 * slot); }

Eigen::Matrix2d EkfSlam::landmarkCovariance(int slot) const {
  return P_.block<2, 2>(3 + 2 * slot, 3 + 2 * slot);
}

void EkfSlam::predict(const PoseIncrement& increment) {
  Eigen::Matrix3d G;
  Eigen::Matrix3d R;
  const Pose2 moved = predictPose(pose(), increment, &G, &R);
  if (options_.first_estimate_jacobians) {
    // Phi of the first-estimates EKF: the heading moves the position by the difference of
    // the positions predicted at this step and the previous one.
    G(0, 2) = -(moved.y() - predicted_pose_.y());
    G(1, 2) = moved.x() - predicted_pose_.x();
  }
  predicted_pose_ = moved.vector();
  x_.head<3>() = moved.vector();
  const Eigen::Index n = dim_ - 3;
  P_.topLeftCorner<3, 3>() = G * P_.topLeftCorner<3, 3>() * G.transpose() + R;
  if (n > 0) {
    const Eigen::Matrix<double, 3, Eigen::Dynamic> cross = G * P_.block(0, 3, 3, n);
    P_.block(0, 3, 3, n) = cross;
    P_.block(3, 0, n, 3) = cross.transpose();
  }
}

void EkfSlam::predictWithAbsoluteHeading(const Eigen::Vector2d& translation_m,
                                         const Eigen::Matrix2d& translation_covariance_m2,
                                         double heading_rad, double heading_sigma_rad) {
  Eigen::Matrix3d G;
  Eigen::Matrix3d R;
  const Pose2 moved = core::predictWithAbsoluteHeading(pose(), translation_m, translation_covariance_m2,
                                                       heading_rad, heading_sigma_rad, &G, &R);
  predicted_pose_ = moved.vector();
  x_.head<3>() = moved.vector();
  const Eigen::Index n = dim_ - 3;
  P_.topLeftCorner<3, 3>() = G * P_.topLeftCorner<3, 3>() * G.transpose() + R;
  if (n > 0) {
    const Eigen::Matrix<double, 3, Eigen::Dynamic> cross = G * P_.block(0, 3, 3, n);
    P_.block(0, 3, 3, n) = cross;
    P_.block(3, 0, n, 3) = cross.transpose();
  }
}

bool EkfSlam::applyUpdate(const Eigen::MatrixXd& PHt, const Eigen::MatrixXd& S, const Eigen::VectorXd& nu) {
  const Eigen::Index k = S.rows();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !nu.allFinite()) return false;
  const Eigen::MatrixXd K = ldlt.solve(PHt.transpose()).transpose();  // dim x k
  x_.head(dim_) += K * nu;
  x_(2) = wrapAngle(x_(2));
  // Joseph form P' = (I - KH) P (I - KH)^T + K Q K^T, written as P + U W U^T with
  // U = [K, P H^T] and W = [[S, -I], [-I, 0]]: one pass over P, valid for any gain.
  Eigen::MatrixXd U(dim_, 2 * k);
  U << K, PHt;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(2 * k, 2 * k);
  W.topLeftCorner(k, k) = S;
  W.topRightCorner(k, k) = -Eigen::MatrixXd::Identity(k, k);
  W.bottomLeftCorner(k, k) = -Eigen::MatrixXd::Identity(k, k);
  const Eigen::MatrixXd WUt = W * U.transpose();
  P_.topLeftCorner(dim_, dim_).noalias() += U * WUt;
  if (++updates_since_symmetrise_ >= kSymmetriseEvery) symmetrise();
  return true;
}

void EkfSlam::symmetrise() {
  auto P = P_.topLeftCorner(dim_, dim_);
  for (Eigen::Index c = 0; c < dim_; ++c) {
    for (Eigen::Index r = c + 1; r < dim_; ++r) {
      const double mean = 0.5 * (P(r, c) + P(c, r));
      P(r, c) = mean;
      P(c, r) = mean;
    }
  }
  updates_since_symmetrise_ = 0;
}

void EkfSlam::correctHeading(double heading_rad, double sigma_rad) {
  if (!(sigma_rad > 0.0)) throw std::invalid_argument("heading sigma must be > 0");
  Eigen::MatrixXd PHt = P_.block(0, 2, dim_, 1);
  Eigen::MatrixXd S(1, 1);
  S(0, 0) = P_(2, 2) + sigma_rad * sigma_rad;
  Eigen::VectorXd nu(1);
  nu(0) = wrapAngle(heading_rad - x_(2));
  applyUpdate(PHt, S, nu);  // S >= sigma^2 > 0: always applied
}

void EkfSlam::measurementJacobians(int slot, Eigen::Matrix<double, 2, 3>* Hp, Eigen::Matrix2d* Hl) const {
  if (options_.first_estimate_jacobians) {
    predictRangeBearing(Pose2::fromVector(predicted_pose_), first_estimates_[static_cast<std::size_t>(slot)], Hp, Hl);
  } else {
    predictRangeBearing(pose(), landmarkPosition(slot), Hp, Hl);
  }
}

bool EkfSlam::update(int slot, const Observation& observation) {
  requirePositive(observation.covariance);
  const Eigen::Index l = 3 + 2 * slot;
  Eigen::Matrix<double, 2, 3> Hp;
  Eigen::Matrix2d Hl;
  measurementJacobians(slot, &Hp, &Hl);
  const Eigen::Vector2d predicted = predictRangeBearing(pose(), x_.segment<2>(l));
  const Eigen::MatrixXd PHt = P_.block(0, 0, dim_, 3) * Hp.transpose() + P_.block(0, l, dim_, 2) * Hl.transpose();
  const Eigen::Matrix2d S = Hp * PHt.topRows<3>() + Hl * PHt.middleRows<2>(l) + observation.covariance;
  const Eigen::VectorXd nu = rangeBearingInnovation(observation.range_bearing, predicted);
  return applyUpdate(PHt, S, nu);
}

int EkfSlam::augment(const Observation& observation, int id) {
  requirePositive(observation.covariance);
  Eigen::Matrix<double, 2, 3> Fp;
  Eigen::Matrix2d Fz;
  const Eigen::Vector2d m = landmarkFromRangeBearing(pose(), observation.range_bearing, &Fp, &Fz);
  reserve(dim_ + 2);
  const Eigen::Matrix<double, 2, Eigen::Dynamic> A = Fp * P_.block(0, 0, 3, dim_);  // eq. 33
  const Eigen::Matrix2d B = Fp * P_.topLeftCorner<3, 3>() * Fp.transpose() +
                            Fz * observation.covariance * Fz.transpose();  // eq. 34
  P_.block(dim_, 0, 2, dim_) = A;
  P_.block(0, dim_, dim_, 2) = A.transpose();
  P_.block<2, 2>(dim_, dim_) = 0.5 * (B + B.transpose());
  x_.segment<2>(dim_) = m;
  dim_ += 2;
  LandmarkRecord record;
  record.id = id;
  landmarks_.push_back(record);
  first_estimates_.push_back(m);
  return landmarkCount() - 1;
}

void EkfSlam::removeLandmark(int slot) {
  const Eigen::Index l = 3 + 2 * slot;
  const Eigen::Index tail = dim_ - l - 2;
  if (tail > 0) {
    P_.block(l, 0, tail, dim_) = P_.block(l + 2, 0, tail, dim_).eval();
    P_.block(0, l, dim_, tail) = P_.block(0, l + 2, dim_, tail).eval();
    x_.segment(l, tail) = x_.segment(l + 2, tail).eval();
  }
  dim_ -= 2;
  landmarks_.erase(landmarks_.begin() + slot);
  first_estimates_.erase(first_estimates_.begin() + slot);
}

int EkfSlam::slotOfId(int id) const {
  for (std::size_t i = 0; i < landmarks_.size(); ++i) {
    if (landmarks_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

void EkfSlam::innovation(const Observation& obs, int slot, Eigen::Vector2d* nu, Eigen::Matrix2d* S) const {
  const Eigen::Index l = 3 + 2 * slot;
  Eigen::Matrix<double, 2, 3> Hp;
  Eigen::Matrix2d Hl;
  // Gating asks how far the sighting is from the landmark as now estimated: the Jacobians at
  // the current estimates (the first-estimates ones serve the update's consistency).
  const Eigen::Vector2d predicted = predictRangeBearing(pose(), x_.segment<2>(l), &Hp, &Hl);
  *nu = rangeBearingInnovation(obs.range_bearing, predicted);
  const Eigen::Matrix2d cross = Hp * P_.block<3, 2>(0, l) * Hl.transpose();
  *S = Hp * P_.topLeftCorner<3, 3>() * Hp.transpose() + cross + cross.transpose() +
       Hl * P_.block<2, 2>(l, l) * Hl.transpose() + obs.covariance;
}

Eigen::Vector2d EkfSlam::observedPosition(const Observation& obs) const {
  return landmarkFromRangeBearing(pose(), obs.range_bearing);
}

Eigen::MatrixXd EkfSlam::jointInnovationCovariance(const std::vector<Observation>& observations,
                                                   const std::vector<std::pair<int, int>>& pairs) const {
  const auto k = static_cast<Eigen::Index>(pairs.size());
  std::vector<Eigen::Matrix<double, 2, 3>> Hp(pairs.size());
  std::vector<Eigen::Matrix2d> Hl(pairs.size());
  for (std::size_t a = 0; a < pairs.size(); ++a) {
    predictRangeBearing(pose(), x_.segment<2>(3 + 2 * pairs[a].second), &Hp[a], &Hl[a]);
  }
  Eigen::MatrixXd S(2 * k, 2 * k);
  for (std::size_t a = 0; a < pairs.size(); ++a) {
    const Eigen::Index la = 3 + 2 * pairs[a].second;
    for (std::size_t b = a; b < pairs.size(); ++b) {
      const Eigen::Index lb = 3 + 2 * pairs[b].second;
      Eigen::Matrix2d block = Hp[a] * P_.topLeftCorner<3, 3>() * Hp[b].transpose() +
                              Hp[a] * P_.block<3, 2>(0, lb) * Hl[b].transpose() +
                              Hl[a] * P_.block<2, 3>(la, 0) * Hp[b].transpose() +
                              Hl[a] * P_.block<2, 2>(la, lb) * Hl[b].transpose();
      if (a == b) block += observations[static_cast<std::size_t>(pairs[a].first)].covariance;
      S.block<2, 2>(2 * static_cast<Eigen::Index>(a), 2 * static_cast<Eigen::Index>(b)) = block;
      S.block<2, 2>(2 * static_cast<Eigen::Index>(b), 2 * static_cast<Eigen::Index>(a)) = block.transpose();
    }
  }
  return S;
}

Eigen::Matrix2d EkfSlam::innovationCrossCovariance(const std::vector<Observation>& /*observations*/,
                                                   std::pair<int, int> a, std::pair<int, int> b) const {
  Eigen::Matrix<double, 2, 3> Hpa;
  Eigen::Matrix<double, 2, 3> Hpb;
  Eigen::Matrix2d Hla;
  Eigen::Matrix2d Hlb;
  const Eigen::Index la = 3 + 2 * a.second;
  const Eigen::Index lb = 3 + 2 * b.second;
  predictRangeBearing(pose(), x_.segment<2>(la), &Hpa, &Hla);
  predictRangeBearing(pose(), x_.segment<2>(lb), &Hpb, &Hlb);
  // Distinct observations share no noise: only the state's covariance couples them.
  return Hpa * P_.topLeftCorner<3, 3>() * Hpb.transpose() + Hpa * P_.block<3, 2>(0, lb) * Hlb.transpose() +
         Hla * P_.block<2, 3>(la, 0) * Hpb.transpose() + Hla * P_.block<2, 2>(la, lb) * Hlb.transpose();
}

CorrectionReport EkfSlam::correct(const std::vector<Observation>& observations, Stamp stamp) {
  CorrectionReport report;
  report.landmark_ids.assign(observations.size(), -1);
  AssociationStats stats;
  const std::vector<int> decisions = associate(*this, observations, options_.association, gates_, &stats);
  report.association_budget_exhausted = stats.budget_exhausted;
  report.nis = stats.nis;
  report.nis_dof = stats.nis_dof;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const int decision = decisions[i];
    if (decision == kRejected) {
      ++report.rejected;
      continue;
    }
    int slot = decision;
    if (decision == kNewLandmark && landmarkCount() >= options_.lifecycle.max_landmarks) {
      ++report.rejected;
      ++report.refused_at_landmark_limit;
      continue;
    }
    if (decision == kNewLandmark) {
      const bool use_known = options_.association.method == AssociationMethod::kKnownIds &&
                             observations[i].known_id.has_value();
      const int id = use_known ? *observations[i].known_id : next_id_++;
      slot = augment(observations[i], id);
      landmarks_[static_cast<std::size_t>(slot)].first_seen = stamp;
      ++report.added;
    } else if (update(slot, observations[i])) {
      ++report.updated;
    } else {
      ++report.rejected;  // numerically unusable (degenerate innovation covariance)
      continue;
    }
    if (recordSighting(landmarks_[static_cast<std::size_t>(slot)], stamp, options_.lifecycle)) {
      // Confirmed: its linearisation point from now on is the estimate of several sightings,
      // not the one sighting that created it (which may have been an outlier).
      first_estimates_[static_cast<std::size_t>(slot)] = landmarkPosition(slot);
    }
    report.landmark_ids[i] = landmarks_[static_cast<std::size_t>(slot)].id;
  }
  if (monitor_.add(report.nis, report.nis_dof) == ConsistencyState::kOverconfident && options_.consistency_recovery) {
    widenPoseUncertainty(monitor_.ratio());
    monitor_.countRecovery();
    monitor_.restart();
  }
  // Known ids are trusted to be real landmarks; only self-made ones can be spurious.
  if (options_.association.method == AssociationMethod::kKnownIds) return report;
  for (int slot = landmarkCount() - 1; slot >= 0; --slot) {
    if (shouldDrop(landmarks_[static_cast<std::size_t>(slot)], stamp, options_.lifecycle)) removeLandmark(slot);
  }
  return report;
}

void EkfSlam::widenPoseUncertainty(double factor) {
  if (!(factor >= 1.0) || !std::isfinite(factor)) throw std::invalid_argument("widening factor must be >= 1");
  // P + (factor - 1) diag(P_pp, 0): a positive semi-definite addition, as process noise is.
  P_.topLeftCorner<3, 3>() *= factor;
}

void EkfSlam::fillSnapshot(Snapshot& snapshot) const {
  snapshot.consistency.state = consistencyStateName(monitor_.state());
  snapshot.consistency.nis_ratio = monitor_.ratio();
  snapshot.consistency.upper_ratio = monitor_.upperRatio();
  snapshot.consistency.recoveries = monitor_.counts().recoveries;
  snapshot.filter = "ekf";
  snapshot.world_from_body = pose();
  snapshot.pose_covariance = poseCovariance();
  snapshot.landmarks.clear();
  snapshot.landmarks.reserve(landmarks_.size());
  for (int slot = 0; slot < landmarkCount(); ++slot) {
    const LandmarkRecord& r = landmarks_[static_cast<std::size_t>(slot)];
    snapshot.landmarks.push_back({r.id, landmarkPosition(slot), landmarkCovariance(slot), r.sightings, r.permanent});
  }
}

}  // namespace tankside::core
