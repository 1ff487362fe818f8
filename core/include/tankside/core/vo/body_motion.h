#pragma once
// From image shift to vehicle motion: the seed paper's eq. 14, body (dx, dy) = c * axes *
// (du, dv), with its covariance. Eqs. 15-17 (rotating that motion into the world by the
// compass heading and summing it) are slam/motion_model.h's predictWithAbsoluteHeading,
// which every filter and `tankside-cli deadreckon` use.

#include <optional>

#include <Eigen/Core>

#include "tankside/core/vo/shift_estimator.h"
#include "tankside/core/vo/vo_options.h"

namespace tankside::core {

struct BodyMotion {
  // Body frame, +x forward, +y left: the motion of the point under the camera's centre, in
  // the axes of the current frame (the frame the shift was measured in).
  Eigen::Vector2d delta_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();
  // The vehicle's turn, counter-clockwise, where the method measures one (refined).
  std::optional<double> rotation_rad{};
  double rotation_variance_rad2 = 0.0;
};

// The image turns the same way as the vehicle when the camera-to-body axes mirror (the
// seed's mount, x=+v,y=+u: a left turn turns +u towards +v), the other way when they do not.
BodyMotion bodyMotionFromShift(const ShiftEstimate& shift, const VoOptions& options);

// The scale c of eq. 14 from a shift measured over a known travelled distance (the seed
// paper's calibration): distance / |(du, dv)|. Throws std::invalid_argument when the shift is
// too small to divide by or the distance is not positive.
double scaleFromShift(double du_px, double dv_px, double distance_m);

}  // namespace tankside::core
