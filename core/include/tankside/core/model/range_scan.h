#pragma once
// A 2D range scan in the vehicle body frame: what the laser-line rangefinder produces per
// forward frame (one reading per image segment) and what dense laser logs provide.
//
// Bearings are counter-clockwise from body +x in radians; ranges in metres along the bearing.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace tankside::core {

struct RangeReading {
  double bearing_rad = 0.0;
  double range_m = 0.0;
  // One-sigma range uncertainty; 0 when the source gives none (the consumer then applies
  // its configured default).
  double sigma_m = 0.0;
  bool valid = false;
};

struct RangeScan {
  std::vector<RangeReading> readings;
  double max_range_m = 0.0;

  // A scan of evenly spaced beams, as in an rblog `scan` record. A range <= 0, >= max_range_m
  // or NaN is a beam with no return (kept, marked invalid). Throws std::invalid_argument when
  // the geometry itself is not finite or max_range_m <= 0.
  static RangeScan fromEvenBeams(double angle_min_rad, double angle_increment_rad,
                                 double max_range_m, const std::vector<double>& ranges_m);

  std::size_t validCount() const;
  // Body-frame point of reading i (valid or not).
  Eigen::Vector2d pointOf(std::size_t i) const;
};

}  // namespace tankside::core
