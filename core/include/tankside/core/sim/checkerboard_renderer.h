#pragma once
// Pictures of a printed checkerboard taken by a simulated camera with known intrinsics and
// lens distortion: the input a user gives `tankside-cli calibrate`, with the answer known.

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "tankside/core/camera/camera_model.h"

namespace tankside::core {

struct CheckerboardPattern {
  int inner_rows = 6;     // inner corners down the board
  int inner_cols = 9;     // inner corners across it
  double square_m = 0.03;
};

// The board lies in its own z = 0 plane, its first inner corner at the origin, x along the
// columns and y along the rows; it has a white margin of one square around the squares.
// camera_from_board maps board points into the camera frame (OpenCV axes: +z forward, +x
// right, +y down). Each pixel is the average of 3x3 samples, so edges are anti-aliased the
// way a real lens and sensor blur them. Pixels that see no board show a mid-grey wall.
cv::Mat renderCheckerboard(const CameraModel& camera, const CheckerboardPattern& pattern,
                           const Eigen::Isometry3d& camera_from_board);

}  // namespace tankside::core
