#include "tankside/core/sim/checkerboard_renderer.h"

#include <cmath>

namespace tankside::core {

cv::Mat renderCheckerboard(const CameraModel& camera, const CheckerboardPattern& pattern,
                           const Eigen::Isometry3d& camera_from_board) {
  constexpr int kSamples = 3;
  constexpr double kWhite = 225.0;
  constexpr double kBlack = 25.0;
  constexpr double kWall = 120.0;
  const CameraIntrinsics& k = camera.intrinsics();
  const Eigen::Isometry3d board_from_camera = camera_from_board.inverse();
  const Eigen::Vector3d origin = board_from_camera.translation();
  const double s = pattern.square_m;
  // The board's extent, margin included: squares run from -1 to inner_cols (+1 margin).
  const double x_min = -2.0 * s;
  const double x_max = (pattern.inner_cols + 1) * s;
  const double y_min = -2.0 * s;
  const double y_max = (pattern.inner_rows + 1) * s;
  cv::Mat image(k.height_px, k.width_px, CV_8UC3);
  for (int v = 0; v < k.height_px; ++v) {
    auto* row = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < k.width_px; ++u) {
      double sum = 0.0;
      for (int sy = 0; sy < kSamples; ++sy) {
        for (int sx = 0; sx < kSamples; ++sx) {
          const Eigen::Vector2d pixel(u + (sx + 0.5) / kSamples - 0.5, v + (sy + 0.5) / kSamples - 0.5);
          const Eigen::Vector2d n = camera.undistortPoint(pixel);
          const Eigen::Vector3d ray = board_from_camera.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0);
          double value = kWall;
          if (std::abs(ray.z()) > 1e-12) {
            const double t = -origin.z() / ray.z();
            if (t > 0.0) {
              const double x = origin.x() + t * ray.x();
              const double y = origin.y() + t * ray.y();
              if (x >= x_min && x <= x_max && y >= y_min && y <= y_max) {
                const int i = static_cast<int>(std::floor(x / s));
                const int j = static_cast<int>(std::floor(y / s));
                const bool in_squares = i >= -1 && i <= pattern.inner_cols - 1 && j >= -1 && j <= pattern.inner_rows - 1;
                value = in_squares && ((i + j) & 1) == 0 ? kBlack : kWhite;
              }
            }
          }
          sum += value;
        }
      }
      const auto grey = static_cast<std::uint8_t>(std::lround(sum / (kSamples * kSamples)));
      row[u] = cv::Vec3b(grey, grey, grey);
    }
  }
  return image;
}

}  // namespace tankside::core
