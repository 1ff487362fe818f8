#pragma once
// Forward frames rendered by the simulator for the rangefinder tests: a camera facing a wall
// of a rectangular room at a chosen distance and angle, with the true depth per column.

#include <vector>

#include <opencv2/core/mat.hpp>

#include "tankside/core/sim/forward_camera_renderer.h"
#include "tankside/core/sim/tank_geometry.h"

namespace tankside::core::testing {

struct RenderedLaserFrame {
  cv::Mat image;
  std::vector<double> true_depth_m;  // per undistorted column, NaN without a wall
};

inline Scenario wideRoom() {
  Scenario s;
  s.name = "laser-test-room";
  s.walls_m = {{0.0, 0.0}, {9.0, 0.0}, {9.0, 7.0}, {0.0, 7.0}};
  s.start = Pose2(1.0, 1.0, 0.0);
  s.waypoints_m = {{2.0, 1.0}};
  return s;
}

// The camera at `depth_m` from the room's east wall (x = 9), at y, its axis turned by
// `yaw_rad` from the wall's normal.
inline RenderedLaserFrame renderWall(const ForwardCameraOptions& options, double depth_m, double y_m = 3.5,
                                     double yaw_rad = 0.0, std::uint64_t seed = 1) {
  static const Scenario room = wideRoom();
  static const TankGeometry tank(room);
  ForwardCameraRenderer renderer(options, tank, seed);
  const Pose2 camera(9.0 - depth_m, y_m, yaw_rad);
  const Pose2 body = camera * Pose2(options.offset_x_m, options.offset_y_m, options.yaw_offset_rad).inverse();
  return {renderer.render(body), renderer.trueDepths(body)};
}

// Looking into the room's north-east corner from (x, y), heading `yaw_rad`.
inline RenderedLaserFrame renderFrom(const ForwardCameraOptions& options, const Pose2& camera, std::uint64_t seed = 1) {
  static const Scenario room = wideRoom();
  static const TankGeometry tank(room);
  ForwardCameraRenderer renderer(options, tank, seed);
  const Pose2 body = camera * Pose2(options.offset_x_m, options.offset_y_m, options.yaw_offset_rad).inverse();
  return {renderer.render(body), renderer.trueDepths(body)};
}

}  // namespace tankside::core::testing
