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
}

CompassModel::CompassModel(const CompassOptions& options, std::uint64_t seed)
    : options_(options), random_(seed) {
  options_.check();
  disturbance_phase_rad_ = random_.uniform(-kPi, kPi);
}

double CompassModel::measure(double true_heading_rad, double wall_distance_m) {
  double reading = true_heading_rad + options_.bias_rad + options_.noise_sigma_rad * random_.gaussian();
  if (options_.wall_disturbance_rad > 0.0) {
    reading += options_.wall_disturbance_rad *
               std::exp(-std::max(wall_distance_m, 0.0) / options_.disturbance_range_m) *
               std::cos(true_heading_rad - disturbance_phase_rad_);
  }
  return wrapAngle(reading);
}

}  // namespace tankside::core
