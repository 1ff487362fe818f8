#pragma once
// The undistorted normalised coordinates (x, y) of every pixel of a distorted image, computed
// once per camera so that renderers and rectifiers need no per-frame iteration.

#include <opencv2/core/mat.hpp>

#include "tankside/core/camera/camera_model.h"

namespace tankside::core {

// A CV_32FC2 map of size (height / step) x (width / step) (rounded up). Element (i, j) holds
// the normalised coordinates of the distorted pixel centre at
//   u = step * j + (step - 1) / 2,  v = step * i + (step - 1) / 2,
// i.e. the centre of the step x step block it stands for. Throws std::invalid_argument for
// step < 1.
cv::Mat normalisedCoordinateMap(const CameraModel& camera, int step = 1);

}  // namespace tankside::core
