#pragma once
// The rendered 640x480 forward frame the rangefinder benchmarks share: a 3.5 m x 3 m room seen
// from (1.2, 1.1) at 0.55 rad, a wall and a corner 1.5-3 m away. Made once per program.

#include <opencv2/core/mat.hpp>

#include "tankside/core/sim/forward_camera_renderer.h"
#include "tankside/core/sim/scenario.h"
#include "tankside/core/sim/tank_geometry.h"

namespace tankside::bench {

struct BenchFrame {
  core::ForwardCameraOptions camera;
  cv::Mat image;
};

inline const BenchFrame& benchFrame() {
  static const BenchFrame frame = [] {
    BenchFrame f;
    core::Scenario scenario;
    scenario.name = "bench";
    scenario.walls_m = {{0.0, 0.0}, {3.5, 0.0}, {3.5, 3.0}, {0.0, 3.0}};
    scenario.start = core::Pose2(1.0, 1.0, 0.0);
    scenario.waypoints_m = {{2.0, 1.0}};
    const core::TankGeometry tank(scenario);
    core::ForwardCameraRenderer renderer(f.camera, tank, 7);
    f.image = renderer.render(core::Pose2(1.2, 1.1, 0.55));
    return f;
  }();
  return frame;
}

}  // namespace tankside::bench
