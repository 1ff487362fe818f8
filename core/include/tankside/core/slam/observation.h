#pragma once
// A landmark observation as the filters take it: range and bearing in the body frame with
// its covariance, and the landmark's id where the source knows it.

#include <optional>

#include <Eigen/Core>

namespace tankside::core {

struct Observation {
  Eigen::Vector2d range_bearing = Eigen::Vector2d::Zero();  // [range_m, bearing_rad]
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();     // of range_bearing
  std::optional<int> known_id;
};

// What association decided for one observation.
inline constexpr int kNewLandmark = -1;  // no landmark matches: add one
inline constexpr int kRejected = -2;     // ambiguous or an outlier: use it for nothing

}  // namespace tankside::core
