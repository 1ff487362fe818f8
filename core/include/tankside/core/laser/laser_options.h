#pragma once
// Settings of the laser-line rangefinder (`laser.*` parameters, see laser_parameters.h).
//
// Geometry (seed paper section 3): two laser planes, parallel to each other and to the
// optical axis, baseline_m apart, their midpoint centre_offset_m above the axis. On a wall at
// depth z the lines appear at undistorted rows cy - fy (centre_offset_m +- baseline_m / 2) / z,
// so their separation is fy * baseline_m / z (eq. 4) and their midpoint lies at
// cy - separation * centre_offset_m / baseline_m: a pair of candidate rows that does not
// straddle that row is not the two lasers.

#include <string>

namespace tankside::core {

enum class LaserMethod {
  kPaper,    // the seed paper's section 3.4 as written: n brightest green values, 2-means
  kRefined,  // ridge detection, geometric pairing, sub-pixel centres, robust segment fit
};

const char* laserMethodName(LaserMethod method);  // "paper", "refined"

// Where the camera sits on the vehicle, to turn camera-frame readings into the body frame.
struct LaserMounting {
  double offset_x_m = 0.25;    // camera ahead of the body origin
  double offset_y_m = 0.0;     // camera left of the body origin
  double yaw_rad = 0.0;        // optical axis turned from body +x, counter-clockwise
};

struct LaserRangefinderOptions {
  LaserMethod method = LaserMethod::kRefined;
  double baseline_m = 0.10;
  double centre_offset_m = 0.0;
  int segments = 23;
  int columns_per_segment = 6;   // m: columns examined per segment
  int maxima_per_column = 2;     // n: brightest local maxima per column (paper method)
  double threshold = 40.0;       // minimum green value (DN) of a line pixel
  double min_depth_m = 0.35;
  double max_depth_m = 8.0;

  // Refined method only.
  int profile_width_px = 2;            // adjacent pixel columns averaged into each profile
  bool segment_average = true;         // when the columns fail, try their average (faint lines)
  double min_contrast_dn = 10.0;       // a line's green above the background on both sides
  double line_halfwidth_px = 5.0;      // where the background is sampled, each side of a peak
  double max_colour_ratio = 0.5;       // blue or red excess over green excess above which a
                                       // bright ridge is white light, not the green laser
  double max_colour_drop_ratio = 0.2;  // blue or red falling by more than this share of the
                                       // green rise: a green mark, not added laser light
  double midline_tolerance_px = 4.0;   // allowed miss of the pair's midpoint, plus...
  double midline_tolerance_fraction = 0.06;  // ... this fraction of the separation
  double column_agreement_fraction = 0.04;   // columns within this of the median separation
  double min_column_fraction = 0.5;    // of the m columns, at least this many must agree

  // Separation uncertainty (eq. 9 turns it into the depth's).
  double separation_sigma_floor_px = 0.08;  // refined: added to the columns' scatter
  double paper_separation_sigma_px = 1.0;   // paper: integer rows, one pixel

  LaserMounting mounting;

  // Throws std::invalid_argument naming the first bad value: a value alone against its
  // `laser.*` spec in the registry's definitions (laser_parameters.cpp, the one place a range is
  // written), then the combinations.
  void check() const;
};

// Each value of `options` against its `laser.*` spec (laser_parameters.cpp); throws
// std::invalid_argument naming the parameter.
void checkLaserRanges(const LaserRangefinderOptions& options);

}  // namespace tankside::core
