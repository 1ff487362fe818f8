#pragma once
// A trajectory as estimated (a row per filter step, with the pose covariance) and as it truly
// was (ground truth samples). World frame; seconds, metres, radians; covariance in
// (x, y, theta).

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"

namespace tankside::core {

struct TrajectoryRow {
  double t_s = 0.0;
  Pose2 world_from_body{};
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

struct TruthSample {
  double t_s = 0.0;
  Pose2 world_from_body{};
};

}  // namespace tankside::core
