#pragma once
// A noisy range-bearing sighting of a known landmark, for the filter tests.

#include <optional>
#include <random>

#include <Eigen/Core>

#include "tankside/core/model/angle.h"
#include "tankside/core/model/pose2.h"
#include "tankside/core/slam/observation.h"
#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::core::testing {

inline Observation sighting(const Pose2& truth, const Eigen::Vector2d& landmark, double range_sigma,
                            double bearing_sigma, std::mt19937& rng, std::optional<int> id = std::nullopt) {
  std::normal_distribution<double> n(0.0, 1.0);
  Observation o;
  o.range_bearing = predictRangeBearing(truth, landmark);
  o.range_bearing.x() += range_sigma * n(rng);
  o.range_bearing.y() = wrapAngle(o.range_bearing.y() + bearing_sigma * n(rng));
  o.covariance = Eigen::Vector2d(range_sigma * range_sigma, bearing_sigma * bearing_sigma).asDiagonal();
  o.known_id = id;
  return o;
}

}  // namespace tankside::core::testing
