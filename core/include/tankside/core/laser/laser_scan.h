#pragma once
// What the rangefinder makes of one forward frame: one result per vertical image segment,
// left to right, in the camera frame (the `tankside-cli laser` output of formats.md), and the
// body-frame RangeScan that the features step consumes.

#include <cstdint>
#include <vector>

#include "tankside/core/laser/laser_options.h"
#include "tankside/core/model/range_scan.h"

namespace tankside::core {

// Why a segment has no depth (kValid when it has one).
enum class SegmentValidity : std::uint8_t {
  kValid,
  kNoLine,         // no column shows a line above threshold and contrast
  kOneLine,        // lines seen, but never as a pair that fits the lasers' geometry
  kAmbiguous,      // several pairs fit equally well
  kInconsistent,   // too few columns agree on one separation
  kOutOfRange,     // the separation gives a depth outside [min_depth_m, max_depth_m]
  kOutsideImage,   // the segment's columns fall outside the distorted image
};

const char* segmentValidityName(SegmentValidity validity);  // "valid", "no_line", ...

struct LaserSegment {
  int index = 0;
  double bearing_rad = 0.0;     // of the centre column, camera frame, left positive
  double centre_column_px = 0.0;  // undistorted column the bearing is for
  SegmentValidity validity = SegmentValidity::kNoLine;
  // Valid segments only (0 otherwise):
  double depth_m = 0.0;         // along the optical axis, eq. (4)
  double range_m = 0.0;         // depth / cos(bearing)
  double upper_row_px = 0.0;    // undistorted rows of the two lines at the centre column
  double lower_row_px = 0.0;
  double separation_px = 0.0;
  double sigma_m = 0.0;         // one-sigma depth uncertainty, eq. (9)
  int columns_used = 0;

  bool valid() const { return validity == SegmentValidity::kValid; }
};

struct LaserScan {
  std::vector<LaserSegment> segments;
  LaserMethod method = LaserMethod::kRefined;

  std::size_t validCount() const;
  // Body-frame readings, one per segment (invalid ones kept, marked invalid): each valid
  // segment's wall point moved by the camera's mounting; sigma_m the range uncertainty.
  RangeScan toRangeScan(const LaserMounting& mounting, double max_range_m) const;
};

}  // namespace tankside::core
