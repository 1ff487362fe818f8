#pragma once
// A body-frame pose increment with its uncertainty: what every kind of odometry becomes
// (slam/motion_model.h) and what a scan match measures (scanmatch/scan_matcher.h).
//
// Covariance in (dx, dy, dtheta) of the body at the increment's start: metres and radians.

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"

namespace tankside::core {

struct PoseIncrement {
  Pose2 delta;  // previous_from_current, body frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  // The error of the increment per second by which its velocity changes took effect late, as
  // a left perturbation in its start axes (the sum of the velocityChangeCovariance u vectors,
  // moved into those axes): a filter that estimates the actuator lag tau moves by
  // Pose2(tau * lag_error_per_s) * delta. Zero for odometry that is not commanded velocities.
  Eigen::Vector3d lag_error_per_s = Eigen::Vector3d::Zero();
};

}  // namespace tankside::core
