#include "tankside/core/sim/vehicle_disturbance.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tankside/core/model/angle.h"
#include "tankside/core/sim/sim_random.h"

namespace tankside::core {

namespace {

void requireRange(double value, double low, double high, const char* name) {
  if (!(value >= low && value <= high)) {
    throw std::invalid_argument(std::string("vehicle disturbance: ") + name + " " + std::to_string(value) +
                                " is outside [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  }
}

constexpr int kWavesPerSignal = 3;

}  // namespace

void VehicleDisturbanceOptions::check() const {
  requireRange(altitude_oscillation_m, 0.0, 1.0, "altitude_oscillation_m");
  requireRange(altitude_period_s, 0.1, 1e4, "altitude_period_s");
  requireRange(altitude_drift_sigma_m, 0.0, 1.0, "altitude_drift_sigma_m");
  requireRange(altitude_drift_time_s, 0.1, 1e5, "altitude_drift_time_s");
  requireRange(pitch_sigma_rad, 0.0, 0.5, "pitch_sigma_rad");
  requireRange(roll_sigma_rad, 0.0, 0.5, "roll_sigma_rad");
  requireRange(attitude_period_s, 0.1, 1e4, "attitude_period_s");
  requireRange(current_sigma_mps, 0.0, 1.0, "current_sigma_mps");
  requireRange(current_time_s, 0.1, 1e5, "current_time_s");
}

void VehicleDisturbanceOptions::makeClean() {
  altitude_oscillation_m = 0.0;
  altitude_drift_sigma_m = 0.0;
  pitch_sigma_rad = 0.0;
  roll_sigma_rad = 0.0;
  current_sigma_mps = 0.0;
}

VehicleDisturbance::VehicleDisturbance(const VehicleDisturbanceOptions& options, std::uint64_t seed)
    : options_(options) {
  options_.check();
  SimRandom random(seed);
  // Periods spread over a factor of about three around the typical one, so the sum does not
  // repeat within a trial; random phases.
  auto waves = [&random](double period_s) {
    std::vector<Wave> out;
    for (int i = 0; i < kWavesPerSignal; ++i) {
      const double period = period_s * random.uniform(0.55, 1.8);
      out.push_back({2.0 * kPi / period, random.uniform(-kPi, kPi)});
    }
    return out;
  };
  heave_ = {2.0 * kPi / options_.altitude_period_s, random.uniform(-kPi, kPi)};
  drift_ = waves(options_.altitude_drift_time_s);
  pitch_ = waves(options_.attitude_period_s);
  roll_ = waves(options_.attitude_period_s);
  current_x_ = waves(options_.current_time_s);
  current_y_ = waves(options_.current_time_s);
}

double VehicleDisturbance::sum(const std::vector<Wave>& waves, double sigma, double t_s) {
  if (sigma == 0.0) return 0.0;
  double s = 0.0;
  for (const Wave& w : waves) s += std::sin(w.angular_rate_radps * t_s + w.phase_rad);
  return sigma * std::sqrt(2.0 / static_cast<double>(waves.size())) * s;
}

VehicleAttitude VehicleDisturbance::attitudeAt(double t_s) const {
  VehicleAttitude a;
  a.altitude_offset_m = sum(drift_, options_.altitude_drift_sigma_m, t_s);
  if (options_.altitude_oscillation_m > 0.0) {
    a.altitude_offset_m +=
        options_.altitude_oscillation_m * std::sin(heave_.angular_rate_radps * t_s + heave_.phase_rad);
  }
  a.pitch_rad = sum(pitch_, options_.pitch_sigma_rad, t_s);
  a.roll_rad = sum(roll_, options_.roll_sigma_rad, t_s);
  return a;
}

Eigen::Vector2d VehicleDisturbance::currentAt(double t_s) const {
  return {sum(current_x_, options_.current_sigma_mps, t_s), sum(current_y_, options_.current_sigma_mps, t_s)};
}

}  // namespace tankside::core
