#include "tankside/core/slam/range_bearing_model.h"

#include <cmath>

#include "tankside/core/model/angle.h"

namespace tankside::core {

Eigen::Vector2d predictRangeBearing(const Pose2& world_from_body, const Eigen::Vector2d& landmark_m,
                                    Eigen::Matrix<double, 2, 3>* d_pose,
                                    Eigen::Matrix2d* d_landmark) {
  const double dx = landmark_m.x() - world_from_body.x();
  const double dy = landmark_m.y() - world_from_body.y();
  const double q = dx * dx + dy * dy;
  const double r = std::sqrt(q);
  if (d_pose != nullptr) {
    *d_pose << -dx / r, -dy / r, 0.0,  //
        dy / q, -dx / q, -1.0;
  }
  if (d_landmark != nullptr) {
    *d_landmark << dx / r, dy / r,  //
        -dy / q, dx / q;
  }
  return {r, wrapAngle(std::atan2(dy, dx) - world_from_body.theta())};
}

Eigen::Vector2d landmarkFromRangeBearing(const Pose2& world_from_body,
                                         const Eigen::Vector2d& range_bearing,
                                         Eigen::Matrix<double, 2, 3>* d_pose,
                                         Eigen::Matrix2d* d_range_bearing) {
  const double r = range_bearing.x();
  const double angle = world_from_body.theta() + range_bearing.y();
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  if (d_pose != nullptr) {
    *d_pose << 1.0, 0.0, -r * s,  //
        0.0, 1.0, r * c;
  }
  if (d_range_bearing != nullptr) {
    *d_range_bearing << c, -r * s,  //
        s, r * c;
  }
  return {world_from_body.x() + r * c, world_from_body.y() + r * s};
}

Eigen::Vector2d rangeBearingInnovation(const Eigen::Vector2d& z, const Eigen::Vector2d& z_predicted) {
  return {z.x() - z_predicted.x(), wrapAngle(z.y() - z_predicted.y())};
}

}  // namespace tankside::core
