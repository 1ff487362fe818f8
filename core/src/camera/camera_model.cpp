#include "tankside/core/camera/camera_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tankside::core {

namespace {

void requireFinite(double value, const char* name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("camera: ") + name + " is not finite");
  }
}

}  // namespace

void CameraIntrinsics::check() const {
  if (width_px < 2 || width_px > 16384) {
    throw std::invalid_argument("camera: width_px " + std::to_string(width_px) +
                                " is outside 2..16384");
  }
  if (height_px < 2 || height_px > 16384) {
    throw std::invalid_argument("camera: height_px " + std::to_string(height_px) +
                                " is outside 2..16384");
  }
  requireFinite(fx_px, "fx_px");
  requireFinite(fy_px, "fy_px");
  requireFinite(cx_px, "cx_px");
  requireFinite(cy_px, "cy_px");
  if (fx_px <= 0.0) throw std::invalid_argument("camera: fx_px must be positive");
  if (fy_px <= 0.0) throw std::invalid_argument("camera: fy_px must be positive");
}

void PlumbBobDistortion::check() const {
  requireFinite(k1, "k1");
  requireFinite(k2, "k2");
  requireFinite(p1, "p1");
  requireFinite(p2, "p2");
  requireFinite(k3, "k3");
}

CameraModel::CameraModel(const CameraIntrinsics& intrinsics, const PlumbBobDistortion& distortion)
    : intrinsics_(intrinsics), distortion_(distortion) {
  intrinsics_.check();
  distortion_.check();
}

Eigen::Vector2d CameraModel::distortPoint(const Eigen::Vector2d& normalised) const {
  const double x = normalised.x();
  const double y = normalised.y();
  const auto& d = distortion_;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const double xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
  return {intrinsics_.fx_px * xd + intrinsics_.cx_px, intrinsics_.fy_px * yd + intrinsics_.cy_px};
}

Eigen::Vector2d CameraModel::undistortPoint(const Eigen::Vector2d& pixel) const {
  const double xd = (pixel.x() - intrinsics_.cx_px) / intrinsics_.fx_px;
  const double yd = (pixel.y() - intrinsics_.cy_px) / intrinsics_.fy_px;
  if (distortion_.isZero()) return {xd, yd};
  const auto& d = distortion_;
  double x = xd;
  double y = yd;
  // The fixed point x = (x_d - tangential(x)) / radial(x) is the one OpenCV iterates; we run it
  // to convergence rather than a fixed five steps so that image corners are exact too.
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double dx = 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
    const double dy = d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
    const Eigen::Vector2d error = distortPoint({x, y}) - pixel;
    if (std::abs(error.x()) < 1e-10 && std::abs(error.y()) < 1e-10) break;
  }
  return {x, y};
}

Eigen::Vector2d CameraModel::normalisedToIdealPixel(const Eigen::Vector2d& normalised) const {
  return {intrinsics_.fx_px * normalised.x() + intrinsics_.cx_px,
          intrinsics_.fy_px * normalised.y() + intrinsics_.cy_px};
}

Eigen::Vector2d CameraModel::idealPixelToNormalised(const Eigen::Vector2d& pixel) const {
  return {(pixel.x() - intrinsics_.cx_px) / intrinsics_.fx_px,
          (pixel.y() - intrinsics_.cy_px) / intrinsics_.fy_px};
}

}  // namespace tankside::core
