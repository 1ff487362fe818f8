#pragma once
// The motion model shared by both filters.
//
// Every kind of control the logs carry becomes a body-frame pose increment with a covariance
// in (dx, dy, dtheta): wheel odometry (`odom_delta`), commanded or measured velocities held
// over an interval (`odom_vw`), and visual-odometry translations (`vo`), with the turn where the
// visual odometry measured it. The pose moves as
// world_from_body' = world_from_body * increment; G and V are the Jacobians of that
// composition and R = V M V^T (seed paper eqs. 25-27).
//
// The seed's own suite sets the heading from the compass instead (eqs. 15-17):
// predictWithAbsoluteHeading() moves by R(heading) * translation and takes the heading as is.

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"
#include "tankside/core/model/pose_increment.h"

namespace tankside::core {

// Odometry noise as random walks: the error variance grows linearly with the distance
// travelled, the angle turned and the time elapsed, so that the same motion gets the same
// uncertainty whether odometry reports it in one increment or in a hundred. (A standard
// deviation proportional to each increment would shrink with the reporting rate.)
struct OdometryNoise {
  double translation_per_sqrt_m = 0.10;    // m after 1 m travelled (grows with sqrt of distance)
  double translation_per_sqrt_rad = 0.02;  // m after 1 rad turned
  double rotation_per_sqrt_rad = 0.10;     // rad after 1 rad turned
  double rotation_per_sqrt_m = 0.05;       // rad after 1 m travelled
  double translation_per_sqrt_s = 0.01;    // m after 1 s (slip, actuator lag)
  double rotation_per_sqrt_s = 0.01;       // rad after 1 s
  // Visual odometry's scale: the camera's metres per pixel follow the vehicle's altitude,
  // which wanders around the height the scale was calibrated at, so its translations carry an
  // error along the motion that a per-frame covariance leaves out. As a random walk: relative
  // scale error times the square root of the distance over which it holds (5 % over 4 m).
  double vo_scale_per_sqrt_m = 0.10;       // m after 1 m travelled, along the motion

  void check() const;  // throws std::invalid_argument naming a negative or non-finite value
};

// A body-frame increment measured by odometry over `dt_s` seconds.
PoseIncrement incrementFromDelta(const Pose2& delta, double dt_s, const OdometryNoise& noise);

// Forward speed and yaw rate held for dt_s (arc motion, exact for constant v and w).
PoseIncrement incrementFromVelocity(double forward_mps, double yaw_rate_radps, double dt_s,
                                    const OdometryNoise& noise);

// The error of not knowing exactly when a change of held velocity took effect: a change
// from (v0, w0) to (v1, w1) that applies t seconds later than its stamp leaves the body
// (v0 - v1) t further along its x axis and turned by (w0 - w1) t, so a timing error of
// sigma_s seconds (one sigma) adds sigma_s^2 * u u^T with u = (v0 - v1, 0, w0 - w1), in the
// body axes at the change (a left perturbation: composeIncrements({identity, this}, motion)).
// Rank one: sampling from it alone moves along one line.
Eigen::Matrix3d velocityChangeCovariance(double from_forward_mps, double from_yaw_rate_radps,
                                         double to_forward_mps, double to_yaw_rate_radps,
                                         double timing_sigma_s);
// u itself: the error per second of lateness of that change.
Eigen::Vector3d velocityChangeLagError(double from_forward_mps, double from_yaw_rate_radps,
                                       double to_forward_mps, double to_yaw_rate_radps);

// A small left perturbation e at the end of `first` (first * E(e) * ...), expressed at its
// start (E(e') * first * ...): e' = Ad(first) e, exact to first order in e.
Eigen::Vector3d perturbationAtStart(const Pose2& first, const Eigen::Vector3d& e);

// A body-frame translation (visual odometry) with its own covariance; the rotation is left to
// the heading sensor, so only the per-second rotation walk is added. A measured covariance
// gets the scale's error added along the translation (vo_scale_per_sqrt_m).
PoseIncrement incrementFromTranslation(const Eigen::Vector2d& delta_m,
                                       const Eigen::Matrix2d& covariance_m2, double dt_s,
                                       const OdometryNoise& noise);

// Visual odometry that measured the turn as well. The translation is measured in the axes of
// the body at the end of the increment, so the increment's (in the axes at its start) is
// R(rotation) * delta_m; the covariance is propagated through that rotation. A zero
// translation covariance or rotation variance means the source gave none: the model's is used;
// a measured translation covariance gets the scale's error added, as above.
PoseIncrement incrementFromVisualOdometry(const Eigen::Vector2d& delta_m,
                                          const Eigen::Matrix2d& covariance_m2, double rotation_rad,
                                          double rotation_variance_rad2, double dt_s,
                                          const OdometryNoise& noise);

// The increment `first` followed by `second` (first * second), their errors independent;
// their lag errors add, the second's moved into the first's start axes.
PoseIncrement composeIncrements(const PoseIncrement& first, const PoseIncrement& second);

// world_from_body * increment. G = d(result)/d(pose), R = V * increment.covariance * V^T.
Pose2 predictPose(const Pose2& world_from_body, const PoseIncrement& increment,
                  Eigen::Matrix3d* G = nullptr, Eigen::Matrix3d* R = nullptr);

// Seed eqs. 15-17: position += R(heading) * translation, heading = the compass heading.
// G = d(result)/d(pose) (the old heading drops out), R from the translation covariance and
// heading_sigma_rad.
Pose2 predictWithAbsoluteHeading(const Pose2& world_from_body, const Eigen::Vector2d& translation_m,
                                 const Eigen::Matrix2d& translation_covariance_m2,
                                 double heading_rad, double heading_sigma_rad,
                                 Eigen::Matrix3d* G = nullptr, Eigen::Matrix3d* R = nullptr);

}  // namespace tankside::core
