#include "tankside/core/sim/sim_options.h"

#include <cmath>
#include <stdexcept>

namespace tankside::core {

void SimOptions::check() const {
  if (!(duration_s >= 0.0 && duration_s <= 1e6)) throw std::invalid_argument("sim: duration_s must be in [0, 1e6]");
  if (!(cruise_speed_mps >= 0.0 && std::isfinite(cruise_speed_mps))) {
    throw std::invalid_argument("sim: cruise_speed_mps must be >= 0");
  }
  if (!(truth_rate_hz > 0.0 && truth_rate_hz <= 1000.0)) {
    throw std::invalid_argument("sim: truth_rate_hz must be in (0, 1000]");
  }
  if (!(latency_s >= 0.0 && latency_s <= 10.0)) throw std::invalid_argument("sim: latency_s must be in [0, 10]");
  if (!(pilot_timeout_s > 0.0 && pilot_timeout_s <= 60.0)) {
    throw std::invalid_argument("sim: pilot_timeout_s must be in (0, 60]");
  }
  if (!(timing_jitter_s >= 0.0 && timing_jitter_s <= 0.05)) {
    throw std::invalid_argument("sim: timing_jitter_s must be in [0, 0.05]");
  }
  if (!(frame_drop_probability >= 0.0 && frame_drop_probability <= 0.9)) {
    throw std::invalid_argument("sim: frame_drop_probability must be in [0, 0.9]");
  }
  vehicle.check();
  route.check();
  forward.check();
  downward.check();
  floor.check();
  compass.check();
  disturbance.check();
}

void SimOptions::makeClean() {
  timing_jitter_s = 0.0;
  frame_drop_probability = 0.0;
  vehicle.makeClean();
  forward.laser.makeClean();
  downward.makeClean();
  floor.makeClean();
  compass.makeClean();
  disturbance.makeClean();
}

}  // namespace tankside::core
