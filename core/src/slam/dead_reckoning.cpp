#include "tankside/core/slam/dead_reckoning.h"

#include <cmath>
#include <stdexcept>

namespace tankside::core {

DeadReckoning::DeadReckoning(const Pose2& initial_pose, const Eigen::Matrix3d& initial_covariance)
    : pose_(initial_pose), covariance_(initial_covariance) {}

void DeadReckoning::predict(const PoseIncrement& increment) {
  Eigen::Matrix3d G;
  Eigen::Matrix3d R;
  pose_ = predictPose(pose_, increment, &G, &R);
  covariance_ = G * covariance_ * G.transpose() + R;
}

void DeadReckoning::predictWithAbsoluteHeading(const Eigen::Vector2d& translation_m,
                                               const Eigen::Matrix2d& translation_covariance_m2,
                                               double heading_rad, double heading_sigma_rad) {
  Eigen::Matrix3d G;
  Eigen::Matrix3d R;
  pose_ = core::predictWithAbsoluteHeading(pose_, translation_m, translation_covariance_m2, heading_rad,
                                           heading_sigma_rad, &G, &R);
  covariance_ = G * covariance_ * G.transpose() + R;
}

void DeadReckoning::correctHeading(double heading_rad, double sigma_rad) {
  pose_ = Pose2(pose_.x(), pose_.y(), heading_rad);
  covariance_.row(2).setZero();
  covariance_.col(2).setZero();
  covariance_(2, 2) = sigma_rad * sigma_rad;
}

CorrectionReport DeadReckoning::correct(const std::vector<Observation>& observations, Stamp) {
  CorrectionReport report;
  report.landmark_ids.assign(observations.size(), -1);
  return report;
}

void DeadReckoning::widenPoseUncertainty(double factor) {
  if (!(factor >= 1.0) || !std::isfinite(factor)) throw std::invalid_argument("widening factor must be >= 1");
  covariance_ *= factor;
}

void DeadReckoning::fillSnapshot(Snapshot& snapshot) const {
  snapshot.filter = name();
  snapshot.world_from_body = pose_;
  snapshot.pose_covariance = covariance_;
  snapshot.landmarks.clear();
}

}  // namespace tankside::core
