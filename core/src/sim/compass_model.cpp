#include "tankside/core/sim/compass_model.h"

#include <cmath>
#include <stdexcept>

#include "tankside/core/model/angle.h"

namespace tankside::core {

void CompassOptions::check() const {
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) throw std::invalid_argument("compass: rate_hz must be in (0, 1000]");
  if (!(noise_sigma_rad >= 0.0 && noise_sigma_rad < 1.0)) {
    throw std::invalid_argument("compass: noise_sigma_rad must be in [0, 1)");
  }
  if (!std::isfinite(bias_rad)) throw std::invalid_argument("compass: bias_rad is not finite");
  if (!(wall_disturbance_rad >= 0.0 && wall_disturbance_rad < kPi)) {
    throw std::invalid_argument("compass: wall_disturbance_rad must be in [0, pi)");
  }
  if (!(disturbance_range_m > 0.0)) throw std::invalid_argument("compass: disturbance_range_m must be positive");
  if (!(hard_iron_rad >= 0.0 && hard_iron_rad < 1.0)) throw std::invalid_argument("compass: hard_iron_rad must be in [0, 1)");
  if (!(soft_iron_rad >= 0.0 && soft_iron_rad < 1.0)) throw std::invalid_argument("compass: soft_iron_rad must be in [0, 1)");
  if (!(bias_walk_sigma_rad >= 0.0 && bias_walk_sigma_rad < 1.0)) {
    throw std::invalid_argument("compass: bias_walk_sigma_rad must be in [0, 1)");
  }
  if (!(bias_walk_time_s > 0.0 && std::isfinite(bias_walk_time_s))) {
    throw std::invalid_argument("compass: bias_walk_time_s must be positive");
  }
  if (!(latency_s >= 0.0 && latency_s <= 1.0)) throw std::invalid_argument("compass: latency_s must be in [0, 1]");
}

void CompassOptions::makeClean() {
  hard_iron_rad = 0.0;
  soft_iron_rad = 0.0;
  bias_walk_sigma_rad = 0.0;
  latency_s = 0.0;
}

CompassModel::CompassModel(const CompassOptions& options, std::uint64_t seed)
    : options_(options), random_(seed) {
  options_.check();
  disturbance_phase_rad_ = random_.uniform(-kPi, kPi);
  // Drawn from a stream of their own, so a clean compass's noise sequence is unchanged.
  SimRandom deviation(deriveSeed(seed, 1));
  hard_iron_phase_rad_ = deviation.uniform(-kPi, kPi);
  soft_iron_phase_rad_ = deviation.uniform(-kPi, kPi);
  walk_random_ = SimRandom(deriveSeed(seed, 2));
}

double CompassModel::measure(double true_heading_rad, double wall_distance_m) {
  double reading = true_heading_rad + options_.bias_rad + options_.noise_sigma_rad * random_.gaussian();
  if (options_.wall_disturbance_rad > 0.0) {
    reading += options_.wall_disturbance_rad *
               std::exp(-std::max(wall_distance_m, 0.0) / options_.disturbance_range_m) *
               std::cos(true_heading_rad - disturbance_phase_rad_);
  }
  reading += options_.hard_iron_rad * std::sin(true_heading_rad + hard_iron_phase_rad_) +
             options_.soft_iron_rad * std::sin(2.0 * true_heading_rad + soft_iron_phase_rad_);
  if (options_.bias_walk_sigma_rad > 0.0) {
    if (first_reading_) {
      bias_walk_rad_ = options_.bias_walk_sigma_rad * walk_random_.gaussian();
    } else {
      const double a = std::exp(-1.0 / (options_.rate_hz * options_.bias_walk_time_s));
      bias_walk_rad_ = a * bias_walk_rad_ + options_.bias_walk_sigma_rad * std::sqrt(1.0 - a * a) * walk_random_.gaussian();
    }
    reading += bias_walk_rad_;
  }
  first_reading_ = false;
  return wrapAngle(reading);
}

}  // namespace tankside::core
