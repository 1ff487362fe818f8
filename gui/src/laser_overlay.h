#pragma once
// The rangefinder's result drawn over the very forward picture it was computed from: each
// segment's two laser lines where they were found, moved back into the distorted picture
// that the camera view shows; green for a reading, amber where the segment was refused.

#include <vector>

#include "camera_view.h"
#include "tankside/core/camera/camera_model.h"
#include "tankside/core/laser/laser_scan.h"

namespace tankside::gui {

std::vector<OverlayMark> laserOverlay(const core::LaserScan& laser, const core::CameraModel& camera);

}  // namespace tankside::gui
