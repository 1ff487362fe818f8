#include "tankside/core/laser/laser_scan.h"

#include <cmath>

namespace tankside::core {

const char* segmentValidityName(SegmentValidity validity) {
  switch (validity) {
    case SegmentValidity::kValid: return "valid";
    case SegmentValidity::kNoLine: return "no_line";
    case SegmentValidity::kOneLine: return "one_line";
    case SegmentValidity::kAmbiguous: return "ambiguous";
    case SegmentValidity::kInconsistent: return "inconsistent";
    case SegmentValidity::kOutOfRange: return "out_of_range";
    case SegmentValidity::kOutsideImage: return "outside_image";
  }
  return "unknown";
}

std::size_t LaserScan::validCount() const {
  std::size_t n = 0;
  for (const LaserSegment& s : segments) n += s.valid() ? 1 : 0;
  return n;
}

RangeScan LaserScan::toRangeScan(const LaserMounting& mounting, double max_range_m) const {
  RangeScan scan;
  scan.max_range_m = max_range_m;
  scan.readings.reserve(segments.size());
  const double c = std::cos(mounting.yaw_rad);
  const double s = std::sin(mounting.yaw_rad);
  for (const LaserSegment& segment : segments) {
    RangeReading reading;
    // The wall point in the camera's plane frame (forward, left), then in the body frame.
    const double depth = segment.valid() ? segment.depth_m : 1.0;
    const double forward = depth;
    const double left = depth * std::tan(segment.bearing_rad);
    const double x = mounting.offset_x_m + c * forward - s * left;
    const double y = mounting.offset_y_m + s * forward + c * left;
    reading.bearing_rad = std::atan2(y, x);
    if (segment.valid()) {
      reading.range_m = std::hypot(x, y);
      // The depth's uncertainty lies along the camera ray, which is nearly the body ray.
      reading.sigma_m = segment.sigma_m / std::cos(segment.bearing_rad);
      reading.valid = reading.range_m < max_range_m;
    }
    scan.readings.push_back(reading);
  }
  return scan;
}

}  // namespace tankside::core
