#include "tankside/core/camera/normalised_coordinate_map.h"

#include <stdexcept>
#include <string>

namespace tankside::core {

cv::Mat normalisedCoordinateMap(const CameraModel& camera, int step) {
  if (step < 1) {
    throw std::invalid_argument("normalisedCoordinateMap: step " + std::to_string(step) +
                                " must be at least 1");
  }
  const int width = camera.intrinsics().width_px;
  const int height = camera.intrinsics().height_px;
  const int cols = (width + step - 1) / step;
  const int rows = (height + step - 1) / step;
  const double centre_offset = (step - 1) / 2.0;
  cv::Mat map(rows, cols, CV_32FC2);
  for (int i = 0; i < rows; ++i) {
    auto* row = map.ptr<cv::Vec2f>(i);
    for (int j = 0; j < cols; ++j) {
      const Eigen::Vector2d n =
          camera.undistortPoint({step * j + centre_offset, step * i + centre_offset});
      row[j] = cv::Vec2f(static_cast<float>(n.x()), static_cast<float>(n.y()));
    }
  }
  return map;
}

}  // namespace tankside::core
