#include "tankside/core/laser/laser_diagnostics.h"

#include <cstdio>

namespace tankside::core {

namespace {

PicturePoint toPicture(const CameraModel& camera, double column_px, double row_px) {
  const Eigen::Vector2d pixel = camera.distortPoint(camera.idealPixelToNormalised({column_px, row_px}));
  return {pixel.x(), pixel.y()};
}

// An undistorted straight run from (u0, v0) to (u1, v1), as it appears in the distorted picture.
std::vector<PicturePoint> pictureRun(const CameraModel& camera, double u0, double v0, double u1, double v1) {
  constexpr int kPoints = 5;
  std::vector<PicturePoint> out;
  out.reserve(kPoints);
  for (int i = 0; i < kPoints; ++i) {
    const double f = static_cast<double>(i) / (kPoints - 1);
    out.push_back(toPicture(camera, u0 + f * (u1 - u0), v0 + f * (v1 - v0)));
  }
  return out;
}

}  // namespace

LaserOverlayGeometry laserOverlayGeometry(const LaserScan& scan, const LaserDiagnostics& diagnostics,
                                          const CameraModel& camera) {
  LaserOverlayGeometry out;
  const double top = diagnostics.row_begin;
  const double bottom = diagnostics.row_end > diagnostics.row_begin ? diagnostics.row_end - 1 : top;
  out.columns.reserve(diagnostics.columns.size());
  for (const LaserColumnTrace& column : diagnostics.columns) {
    out.columns.push_back(pictureRun(camera, column.column_px, top, column.column_px, bottom));
    for (const LaserColumnMaximum& maximum : column.maxima) {
      out.maxima.push_back({toPicture(camera, column.column_px, maximum.row_px), column.segment, maximum.group});
    }
  }
  const double width = camera.intrinsics().width_px;
  const double segment_px = scan.segments.empty() ? width : width / static_cast<double>(scan.segments.size());
  for (const LaserSegment& s : scan.segments) {
    LaserOverlayGeometry::Segment segment;
    segment.index = s.index;
    segment.validity = s.validity;
    const double left = s.centre_column_px - 0.5 * segment_px + 0.5;
    const double right = s.centre_column_px + 0.5 * segment_px - 0.5;
    double label_row = 0.5 * (top + bottom);
    if (s.separation_px > 0.0) {
      segment.upper = pictureRun(camera, left, s.upper_row_px, right, s.upper_row_px);
      segment.lower = pictureRun(camera, left, s.lower_row_px, right, s.lower_row_px);
      label_row = s.upper_row_px - 12.0;
    }
    if (s.valid()) {
      char text[32];
      std::snprintf(text, sizeof text, "%.2f m", s.depth_m);
      segment.label = text;
    } else {
      segment.label = segmentValidityName(s.validity);
    }
    segment.label_at = toPicture(camera, s.centre_column_px, label_row);
    out.segments.push_back(std::move(segment));
  }
  return out;
}

}  // namespace tankside::core
