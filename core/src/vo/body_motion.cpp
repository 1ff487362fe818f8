#include "tankside/core/vo/body_motion.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace tankside::core {

BodyMotion bodyMotionFromShift(const ShiftEstimate& shift, const VoOptions& options) {
  const Eigen::Matrix2d m = options.scale_m_per_px * options.axes.body_from_image;
  BodyMotion motion;
  motion.delta_m = m * Eigen::Vector2d(shift.du_px, shift.dv_px);
  motion.covariance_m2 = m * shift.covariance_px2 * m.transpose();
  if (options.method == VoMethod::kRefined) {
    // A floor point p (body) is seen at -(1/c) A^-1 p in the image, A = body_from_image, so
    // the vehicle's turn by phi turns the image by A^-1 R(-phi) A = R(-det(A) phi).
    motion.rotation_rad = -options.axes.body_from_image.determinant() * shift.dtheta_rad;
    motion.rotation_variance_rad2 = shift.dtheta_variance_rad2;
  }
  return motion;
}

double scaleFromShift(double du_px, double dv_px, double distance_m) {
  if (!(distance_m > 0.0) || !std::isfinite(distance_m)) {
    throw std::invalid_argument("the travelled distance must be a positive number of metres, not " +
                                std::to_string(distance_m));
  }
  const double shift_px = std::hypot(du_px, dv_px);
  // Below a pixel the quantisation and noise of the shift dominate the scale.
  if (!(shift_px >= 1.0)) {
    throw std::invalid_argument("the images moved only " + std::to_string(shift_px) +
                                " px apart: too little to calibrate a scale from");
  }
  return distance_m / shift_px;
}

}  // namespace tankside::core
