#pragma once
// The measurement model of a point landmark seen in range and bearing, and its inverse.
//
// z = h(world_from_body, m) = [range_m, bearing_rad]: the landmark m (world frame) seen from
// the body pose, bearing counter-clockwise from body +x (seed paper eq. 22). The inverse
// f(world_from_body, z) places a sighting in the world (eq. 31). Jacobians are optional
// out-parameters, with respect to the pose (x, y, theta), the landmark (x, y) and z.

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"

namespace tankside::core {

// Bearing wrapped to (-pi, pi]. For a landmark at the pose's position the range is 0 and the
// Jacobians are undefined: callers never feed such a landmark (sightings have range > 0).
Eigen::Vector2d predictRangeBearing(const Pose2& world_from_body, const Eigen::Vector2d& landmark_m,
                                    Eigen::Matrix<double, 2, 3>* d_pose = nullptr,
                                    Eigen::Matrix2d* d_landmark = nullptr);

Eigen::Vector2d landmarkFromRangeBearing(const Pose2& world_from_body,
                                         const Eigen::Vector2d& range_bearing,
                                         Eigen::Matrix<double, 2, 3>* d_pose = nullptr,
                                         Eigen::Matrix2d* d_range_bearing = nullptr);

// z - z_predicted with the bearing difference wrapped.
Eigen::Vector2d rangeBearingInnovation(const Eigen::Vector2d& z, const Eigen::Vector2d& z_predicted);

}  // namespace tankside::core
