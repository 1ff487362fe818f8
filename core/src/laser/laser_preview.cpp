#include "tankside/core/laser/laser_preview.h"

#include <stdexcept>

namespace tankside::core {

namespace {

bool sameOptions(const LaserRangefinderOptions& a, const LaserRangefinderOptions& b) {
  // Every member that shapes the rangefinder (a byte comparison would also compare padding).
  return a.method == b.method && a.baseline_m == b.baseline_m && a.centre_offset_m == b.centre_offset_m &&
         a.segments == b.segments && a.columns_per_segment == b.columns_per_segment &&
         a.maxima_per_column == b.maxima_per_column && a.threshold == b.threshold &&
         a.min_depth_m == b.min_depth_m && a.max_depth_m == b.max_depth_m &&
         a.profile_width_px == b.profile_width_px && a.segment_average == b.segment_average &&
         a.min_contrast_dn == b.min_contrast_dn && a.line_halfwidth_px == b.line_halfwidth_px &&
         a.max_colour_ratio == b.max_colour_ratio && a.max_colour_drop_ratio == b.max_colour_drop_ratio &&
         a.midline_tolerance_px == b.midline_tolerance_px &&
         a.midline_tolerance_fraction == b.midline_tolerance_fraction &&
         a.column_agreement_fraction == b.column_agreement_fraction &&
         a.min_column_fraction == b.min_column_fraction &&
         a.separation_sigma_floor_px == b.separation_sigma_floor_px &&
         a.paper_separation_sigma_px == b.paper_separation_sigma_px &&
         a.mounting.offset_x_m == b.mounting.offset_x_m && a.mounting.offset_y_m == b.mounting.offset_y_m &&
         a.mounting.yaw_rad == b.mounting.yaw_rad;
}

}  // namespace

LaserPreview::LaserPreview(const CameraModel& camera, cv::Mat frame_bgr) : camera_(camera), frame_(std::move(frame_bgr)) {}

LaserPreviewResult LaserPreview::run(const LaserRangefinderOptions& options) {
  LaserPreviewResult result;
  result.options = options;
  try {
    if (!rangefinder_ || !sameOptions(rangefinder_->options(), options)) {
      rangefinder_.reset();
      rangefinder_.emplace(camera_, options);
    }
    result.scan = rangefinder_->measure(frame_, &result.diagnostics);
  } catch (const std::invalid_argument& e) {
    result.error = e.what();
    result.scan = LaserScan{};
    result.diagnostics = LaserDiagnostics{};
    return result;
  }
  result.overlay = laserOverlayGeometry(result.scan, result.diagnostics, camera_);
  return result;
}

}  // namespace tankside::core
