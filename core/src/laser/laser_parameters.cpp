#include "tankside/core/laser/laser_parameters.h"

#include <cstdint>
#include <string>

#include "tankside/core/model/angle.h"

namespace tankside::core {

namespace {

// One real or integer option: its name, unit, range, description and where it lives.
struct LaserTunable {
  const char* name;
  const char* unit;
  double minimum;
  double maximum;
  bool integer;
  const char* description;
  double LaserRangefinderOptions::*real_field;
  int LaserRangefinderOptions::*int_field;
};

using O = LaserRangefinderOptions;

const LaserTunable kTunables[] = {
    {"laser.baseline_m", "m", 0.001, 10.0, false,
     "distance between the two laser planes; depth = baseline * fy / separation", &O::baseline_m, nullptr},
    {"laser.centre_offset_m", "m", -1.0, 1.0, false,
     "midpoint of the two laser planes above the optical axis", &O::centre_offset_m, nullptr},
    {"laser.segments", "", 1, 1000, true, "vertical image segments, one range reading each", nullptr, &O::segments},
    {"laser.columns_per_segment", "", 1, 256, true, "m: columns examined in each segment", nullptr,
     &O::columns_per_segment},
    {"laser.maxima_per_column", "", 1, 256, true,
     "n: brightest green maxima kept per column (paper method)", nullptr, &O::maxima_per_column},
    {"laser.threshold", "DN", 0.0, 255.0, false,
     "minimum green value of a column maximum (paper method)", &O::threshold, nullptr},
    {"laser.min_depth_m", "m", 0.01, 100.0, false, "nearer walls are refused (and not searched for)",
     &O::min_depth_m, nullptr},
    {"laser.max_depth_m", "m", 0.01, 1000.0, false, "farther walls are refused", &O::max_depth_m, nullptr},
    {"laser.profile_width_px", "px", 1, 15, true,
     "adjacent pixel columns averaged into each examined column (refined method)", nullptr,
     &O::profile_width_px},
    {"laser.min_contrast_dn", "DN", 0.0, 255.0, false,
     "a line's green above the background on both sides, at least (refined; raised in noisy columns)",
     &O::min_contrast_dn, nullptr},
    {"laser.line_halfwidth_px", "px", 1.0, 50.0, false,
     "rows from a line's centre to where its background is measured (refined)", &O::line_halfwidth_px, nullptr},
    {"laser.max_colour_ratio", "", 0.0, 10.0, false,
     "a ridge whose blue or red rise exceeds this share of its green rise is white light, not laser; 0 turns "
     "the test off (refined)",
     &O::max_colour_ratio, nullptr},
    {"laser.max_colour_drop_ratio", "", 0.0, 10.0, false,
     "a ridge whose blue or red falls by more than this share of its green rise is a green mark on the wall, "
     "not added laser light; 0 turns the test off (refined)",
     &O::max_colour_drop_ratio, nullptr},
    {"laser.midline_tolerance_px", "px", 0.0, 1000.0, false,
     "how far a line pair's midpoint may miss the row the geometry predicts (refined)",
     &O::midline_tolerance_px, nullptr},
    {"laser.midline_tolerance_fraction", "", 0.0, 10.0, false,
     "further midpoint tolerance, as a fraction of the separation (mounting tilt) (refined)",
     &O::midline_tolerance_fraction, nullptr},
    {"laser.column_agreement_fraction", "", 0.0, 1.0, false,
     "columns within this fraction of the median separation agree (refined)", &O::column_agreement_fraction,
     nullptr},
    {"laser.min_column_fraction", "", 0.0, 1.0, false,
     "share of a segment's columns that must agree for a reading (refined)", &O::min_column_fraction, nullptr},
    {"laser.separation_sigma_floor_px", "px", 0.0, 100.0, false,
     "separation uncertainty added to the columns' scatter (refined); eq. 9 makes it a depth sigma",
     &O::separation_sigma_floor_px, nullptr},
    {"laser.paper_separation_sigma_px", "px", 0.0, 100.0, false,
     "separation uncertainty of the paper method's integer rows", &O::paper_separation_sigma_px, nullptr},
};

struct MountingTunable {
  const char* name;
  const char* unit;
  double minimum;
  double maximum;
  const char* description;
  double LaserMounting::*field;
};

const MountingTunable kMounting[] = {
    {"laser.camera.offset_x_m", "m", -10.0, 10.0, "forward camera ahead of the body origin", &LaserMounting::offset_x_m},
    {"laser.camera.offset_y_m", "m", -10.0, 10.0, "forward camera left of the body origin", &LaserMounting::offset_y_m},
    {"laser.camera.yaw_rad", "rad", -kPi, kPi, "optical axis turned from body +x, counter-clockwise",
     &LaserMounting::yaw_rad},
};

}  // namespace

void defineLaserParameters(ParameterRegistry& registry) {
  const LaserRangefinderOptions defaults;
  registry.define(ParameterSpec::choice("laser.method", laserMethodName(defaults.method), {"refined", "paper"},
                                        "refined: ridges, geometric pairing, sub-pixel; paper: the seed "
                                        "paper's section 3.4 as written"));
  for (const LaserTunable& t : kTunables) {
    if (t.integer) {
      registry.define(ParameterSpec::integer(t.name, defaults.*(t.int_field), t.unit, t.minimum, t.maximum,
                                             t.description));
    } else {
      registry.define(ParameterSpec::real(t.name, defaults.*(t.real_field), t.unit, t.minimum, t.maximum,
                                          t.description));
    }
  }
  registry.define(ParameterSpec::flag("laser.segment_average", defaults.segment_average,
                                      "when too few columns agree, look for the lines in the average of the "
                                      "segment's columns: reaches fainter lines (refined)"));
  for (const MountingTunable& t : kMounting) {
    registry.define(ParameterSpec::real(t.name, defaults.mounting.*(t.field), t.unit, t.minimum, t.maximum,
                                        t.description));
  }
}

const ParameterRegistry& laserParameterCatalogue() { return parameterCatalogue<defineLaserParameters>(); }

void checkLaserRanges(const LaserRangefinderOptions& options) {
  const ParameterRegistry& specs = laserParameterCatalogue();
  for (const LaserTunable& t : kTunables) {
    if (t.integer) {
      requireParameterValue(specs, t.name, options.*(t.int_field));
    } else {
      requireParameterValue(specs, t.name, options.*(t.real_field));
    }
  }
  for (const MountingTunable& t : kMounting) requireParameterValue(specs, t.name, options.mounting.*(t.field));
}

LaserRangefinderOptions laserOptionsFrom(const ParameterRegistry& registry) {
  LaserRangefinderOptions options;
  options.method = registry.text("laser.method") == "paper" ? LaserMethod::kPaper : LaserMethod::kRefined;
  for (const LaserTunable& t : kTunables) {
    if (t.integer) {
      options.*(t.int_field) = static_cast<int>(registry.integer(t.name));
    } else {
      options.*(t.real_field) = registry.real(t.name);
    }
  }
  options.segment_average = registry.flag("laser.segment_average");
  for (const MountingTunable& t : kMounting) options.mounting.*(t.field) = registry.real(t.name);
  options.check();
  return options;
}

}  // namespace tankside::core
