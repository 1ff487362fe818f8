#include "tankside/core/model/range_scan.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tankside::core {

RangeScan RangeScan::fromEvenBeams(double angle_min_rad, double angle_increment_rad,
                                   double max_range_m, const std::vector<double>& ranges_m) {
  if (!std::isfinite(angle_min_rad) || !std::isfinite(angle_increment_rad) ||
      !std::isfinite(max_range_m) || max_range_m <= 0.0) {
    throw std::invalid_argument("range scan: angle_min " + std::to_string(angle_min_rad) +
                                ", increment " + std::to_string(angle_increment_rad) +
                                " and max_range " + std::to_string(max_range_m) +
                                " must be finite with max_range > 0");
  }
  RangeScan scan;
  scan.max_range_m = max_range_m;
  scan.readings.reserve(ranges_m.size());
  for (std::size_t i = 0; i < ranges_m.size(); ++i) {
    const double r = ranges_m[i];
    RangeReading reading;
    reading.bearing_rad = angle_min_rad + static_cast<double>(i) * angle_increment_rad;
    reading.valid = std::isfinite(r) && r > 0.0 && r < max_range_m;
    reading.range_m = reading.valid ? r : 0.0;
    scan.readings.push_back(reading);
  }
  return scan;
}

std::size_t RangeScan::validCount() const {
  std::size_t n = 0;
  for (const auto& r : readings) n += r.valid ? 1 : 0;
  return n;
}

Eigen::Vector2d RangeScan::pointOf(std::size_t i) const {
  const RangeReading& r = readings.at(i);
  return {r.range_m * std::cos(r.bearing_rad), r.range_m * std::sin(r.bearing_rad)};
}

}  // namespace tankside::core
