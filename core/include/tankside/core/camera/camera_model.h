#pragma once
// A pinhole camera with plumb_bob (Brown-Conrady) lens distortion, in OpenCV's convention.
//
// Pixel coordinates: u to the right, v down, pixel centres at integer coordinates, origin at
// the centre of the top-left pixel (as cv::projectPoints and cv::undistortPoints use them).
// Normalised coordinates: x = X / Z, y = Y / Z in the camera frame (+Z along the optical
// axis, +X right, +Y down), before distortion.
//
// Distortion, with r^2 = x^2 + y^2:
//   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
//   u = fx x_d + cx,  v = fy y_d + cy

#include <Eigen/Core>

namespace tankside::core {

struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 560.0;
  double fy_px = 560.0;
  double cx_px = 319.5;
  double cy_px = 239.5;

  // Throws std::invalid_argument naming the first value that is not usable.
  void check() const;
};

struct PlumbBobDistortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;

  bool isZero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
  // Throws std::invalid_argument for a non-finite coefficient.
  void check() const;
};

class CameraModel {
 public:
  CameraModel() = default;
  // Throws std::invalid_argument when either part fails its check().
  CameraModel(const CameraIntrinsics& intrinsics, const PlumbBobDistortion& distortion);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const PlumbBobDistortion& distortion() const { return distortion_; }

  // Normalised (undistorted) coordinates -> distorted pixel.
  Eigen::Vector2d distortPoint(const Eigen::Vector2d& normalised) const;
  // Distorted pixel -> normalised coordinates, by fixed-point iteration until the distorted
  // re-projection is within 1e-10 px (at most 50 iterations). Accurate over the image and a
  // margin around it for any distortion whose radial factor stays positive there.
  Eigen::Vector2d undistortPoint(const Eigen::Vector2d& pixel) const;

  // Normalised coordinates <-> pixels of the ideal (distortion-free) camera.
  Eigen::Vector2d normalisedToIdealPixel(const Eigen::Vector2d& normalised) const;
  Eigen::Vector2d idealPixelToNormalised(const Eigen::Vector2d& pixel) const;
  // Distorted pixel -> pixel of the ideal camera, what cv::undistortPoints gives with P = K.
  Eigen::Vector2d undistortToIdealPixel(const Eigen::Vector2d& pixel) const {
    return normalisedToIdealPixel(undistortPoint(pixel));
  }

 private:
  CameraIntrinsics intrinsics_;
  PlumbBobDistortion distortion_;
};

}  // namespace tankside::core
