#include "laser_overlay.h"

namespace tankside::gui {

std::vector<OverlayMark> laserOverlay(const core::LaserScan& laser, const core::CameraModel& camera) {
  std::vector<OverlayMark> marks;
  for (const core::LaserSegment& s : laser.segments) {
    if (s.separation_px <= 0.0) continue;
    const QColor colour = s.valid() ? QColor(90, 255, 120) : QColor(255, 180, 60);
    for (double row : {s.upper_row_px, s.lower_row_px}) {
      const Eigen::Vector2d pixel = camera.distortPoint(camera.idealPixelToNormalised({s.centre_column_px, row}));
      marks.push_back({QPointF(pixel.x(), pixel.y()), 8.0, colour});
    }
  }
  return marks;
}

}  // namespace tankside::gui
