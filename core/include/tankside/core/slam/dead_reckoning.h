#pragma once
// Dead reckoning through the filter interface: the controls alone, with the pose covariance
// they imply. The baseline every SLAM result is compared with (seed paper Fig. 27).

#include "tankside/core/slam/slam_filter.h"

namespace tankside::core {

class DeadReckoning : public SlamFilter {
 public:
  DeadReckoning(const Pose2& initial_pose, const Eigen::Matrix3d& initial_covariance);

  const char* name() const override { return "deadreckon"; }
  std::unique_ptr<SlamFilter> clone() const override { return std::make_unique<DeadReckoning>(*this); }
  void predict(const PoseIncrement& increment) override;
  void predictWithAbsoluteHeading(const Eigen::Vector2d& translation_m,
                                  const Eigen::Matrix2d& translation_covariance_m2,
                                  double heading_rad, double heading_sigma_rad) override;
  // A compass reading replaces the heading, as the seed's dead reckoning does.
  void correctHeading(double heading_rad, double sigma_rad) override;
  CorrectionReport correct(const std::vector<Observation>& observations, Stamp stamp) override;
  void widenPoseUncertainty(double factor) override;

  Pose2 pose() const override { return pose_; }
  Eigen::Matrix3d poseCovariance() const override { return covariance_; }
  int landmarkCount() const override { return 0; }
  void fillSnapshot(Snapshot& snapshot) const override;

 private:
  Pose2 pose_;
  Eigen::Matrix3d covariance_;
};

}  // namespace tankside::core
