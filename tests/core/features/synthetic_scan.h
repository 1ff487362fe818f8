#pragma once
// Test scenes for the features tests: wall segments in the world, ray-cast into range scans
// from a known pose with Gaussian range and bearing noise.

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/model/angle.h"
#include "tankside/core/model/pose2.h"
#include "tankside/core/model/range_scan.h"

namespace tankside::core::testing {

struct Wall {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

struct BeamLayout {
  double angle_min_rad = 0.0;
  double increment_rad = 0.0;
  int beams = 0;
  double max_range_m = 0.0;
};

// The rangefinder's 23 segments over 50 degrees; a 180-beam, 1 degree planar laser.
inline BeamLayout rangefinderLayout() {
  return {-degreesToRadians(25.0), degreesToRadians(50.0 / 22.0), 23, 6.0};
}
inline BeamLayout denseLayout() {
  return {-kPi / 2, degreesToRadians(1.0), 181, 30.0};
}

// Distance along the ray (origin, unit direction) to the nearest wall, if any.
inline std::optional<double> castRay(const std::vector<Wall>& walls, const Eigen::Vector2d& origin,
                                     const Eigen::Vector2d& direction) {
  std::optional<double> best;
  for (const Wall& w : walls) {
    const Eigen::Vector2d e = w.b - w.a;
    const double denom = direction.x() * (-e.y()) - direction.y() * (-e.x());
    if (std::abs(denom) < 1e-12) continue;
    const Eigen::Vector2d rhs = w.a - origin;
    const double s = (rhs.x() * (-e.y()) - rhs.y() * (-e.x())) / denom;
    const double u = (direction.x() * rhs.y() - direction.y() * rhs.x()) / denom;
    if (s <= 1e-9 || u < 0.0 || u > 1.0) continue;
    if (!best || s < *best) best = s;
  }
  return best;
}

// A scan seen from world_from_body. Each reading's true bearing is its nominal bearing plus
// N(0, bearing_sigma); its range is the true range plus N(0, range_sigma). With
// report_sigma the readings carry range_sigma as sigma_m, otherwise 0.
inline RangeScan castScan(const std::vector<Wall>& walls, const Pose2& world_from_body,
                          const BeamLayout& layout, double range_sigma_m, double bearing_sigma_rad,
                          std::mt19937_64& rng, bool report_sigma = true) {
  std::normal_distribution<double> unit(0.0, 1.0);
  RangeScan scan;
  scan.max_range_m = layout.max_range_m;
  for (int i = 0; i < layout.beams; ++i) {
    RangeReading reading;
    reading.bearing_rad = layout.angle_min_rad + i * layout.increment_rad;
    const double true_bearing = reading.bearing_rad + bearing_sigma_rad * unit(rng);
    const double world_angle = world_from_body.theta() + true_bearing;
    const std::optional<double> range = castRay(
        walls, world_from_body.translation(), {std::cos(world_angle), std::sin(world_angle)});
    const double noisy = range ? *range + range_sigma_m * unit(rng) : 0.0;
    reading.valid = range.has_value() && noisy > 0.0 && noisy < layout.max_range_m;
    reading.range_m = reading.valid ? noisy : 0.0;
    reading.sigma_m = report_sigma ? range_sigma_m : 0.0;
    scan.readings.push_back(reading);
  }
  return scan;
}

// The closed rectangle [0, width] x [0, height].
inline std::vector<Wall> rectangularRoom(double width_m, double height_m) {
  const Eigen::Vector2d c0(0.0, 0.0), c1(width_m, 0.0), c2(width_m, height_m), c3(0.0, height_m);
  return {{c0, c1}, {c1, c2}, {c2, c3}, {c3, c0}};
}

}  // namespace tankside::core::testing
