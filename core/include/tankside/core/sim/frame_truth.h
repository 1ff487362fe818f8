#pragma once
// Ground truth that accompanies each simulated camera frame. A separate stream beside the
// sensor events: evaluation and tests read it, no estimator ever does.

#include <cstdint>
#include <vector>

#include "tankside/core/model/pose2.h"
#include "tankside/core/model/stamp.h"
#include "tankside/core/sim/downward_camera_renderer.h"

namespace tankside::core {

struct ForwardFrameTruth {
  Stamp capture;
  std::uint64_t sequence = 0;  // the frame's own sequence number
  Pose2 world_from_body{};
  // Wall depth along the optical axis per undistorted image column u (normalised
  // x = (u - cx) / fx), NaN where no laser line falls (no wall within range).
  std::vector<double> depth_m;
};

struct DownwardFrameTruth {
  Stamp capture;
  std::uint64_t sequence = 0;
  Pose2 world_from_body{};
  double m_per_px = 0.0;
  bool has_previous = false;  // false for the first frame, whose shift is zero
  DownwardShift shift;        // since the previous downward frame
};

}  // namespace tankside::core
