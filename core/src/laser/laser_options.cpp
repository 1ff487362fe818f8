#include "tankside/core/laser/laser_options.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tankside/core/model/angle.h"

namespace tankside::core {

namespace {

void requireRange(double value, double low, double high, const char* name) {
  if (!(value >= low && value <= high)) {
    throw std::invalid_argument(std::string("laser: ") + name + " " + std::to_string(value) +
                                " is outside [" + std::to_string(low) + ", " +
                                std::to_string(high) + "]");
  }
}

}  // namespace

const char* laserMethodName(LaserMethod method) {
  return method == LaserMethod::kPaper ? "paper" : "refined";
}

void LaserRangefinderOptions::check() const {
  requireRange(baseline_m, 0.001, 10.0, "baseline_m");
  requireRange(centre_offset_m, -1.0, 1.0, "centre_offset_m");
  requireRange(segments, 1, 1000, "segments");
  requireRange(columns_per_segment, 1, 256, "columns_per_segment");
  requireRange(maxima_per_column, 1, 256, "maxima_per_column");
  requireRange(threshold, 0.0, 255.0, "threshold");
  requireRange(min_depth_m, 0.01, 100.0, "min_depth_m");
  requireRange(max_depth_m, 0.01, 1000.0, "max_depth_m");
  if (!(min_depth_m < max_depth_m)) {
    throw std::invalid_argument("laser: min_depth_m must be below max_depth_m");
  }
  requireRange(profile_width_px, 1, 15, "profile_width_px");
  requireRange(min_contrast_dn, 0.0, 255.0, "min_contrast_dn");
  requireRange(line_halfwidth_px, 1.0, 50.0, "line_halfwidth_px");
  requireRange(max_colour_ratio, 0.0, 10.0, "max_colour_ratio");
  requireRange(max_colour_drop_ratio, 0.0, 10.0, "max_colour_drop_ratio");
  requireRange(midline_tolerance_px, 0.0, 1000.0, "midline_tolerance_px");
  requireRange(midline_tolerance_fraction, 0.0, 10.0, "midline_tolerance_fraction");
  requireRange(column_agreement_fraction, 0.0, 1.0, "column_agreement_fraction");
  requireRange(min_column_fraction, 0.0, 1.0, "min_column_fraction");
  requireRange(separation_sigma_floor_px, 0.0, 100.0, "separation_sigma_floor_px");
  requireRange(paper_separation_sigma_px, 0.0, 100.0, "paper_separation_sigma_px");
  requireRange(mounting.offset_x_m, -10.0, 10.0, "camera offset_x_m");
  requireRange(mounting.offset_y_m, -10.0, 10.0, "camera offset_y_m");
  requireRange(mounting.yaw_rad, -kPi, kPi, "camera yaw_rad");
}

}  // namespace tankside::core
