#pragma once
// What moves a hovering vehicle that its thrusters did not ask for: its altitude above the
// floor and its pitch and roll (which set the downward camera's true scale and where on the
// floor it looks), and a slowly varying water current.
//
// Each is a smooth function of time alone (a sum of a few sinusoids with periods and phases
// drawn from the seed), so it does not depend on how often it is sampled or in which order.
// Altitude in metres above the floor; pitch positive nose up, roll positive right side down
// (body +x forward, +y left, +z up); current in the world frame, m/s.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace tankside::core {

struct VehicleDisturbanceOptions {
  // The depth controller hunts: a slow heave of this amplitude and period ...
  double altitude_oscillation_m = 0.01;
  double altitude_period_s = 15.0;
  // ... on top of a drift of this standard deviation over minutes (buoyancy, the pressure
  // sensor's own drift), so the mean altitude differs from the calibration's.
  double altitude_drift_sigma_m = 0.02;
  double altitude_drift_time_s = 120.0;  // its typical period
  double pitch_sigma_rad = 0.035;        // 2 degrees
  double roll_sigma_rad = 0.035;
  double attitude_period_s = 6.0;        // typical period of the rocking
  double current_sigma_mps = 0.01;       // each world axis
  double current_time_s = 40.0;          // typical period of the current's changes

  void check() const;  // throws std::invalid_argument naming a bad value
  // No disturbance at all: the vehicle flies at the calibrated height, level, in still water.
  void makeClean();
};

struct VehicleAttitude {
  double altitude_offset_m = 0.0;  // above the nominal (calibrated) camera height
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

class VehicleDisturbance {
 public:
  VehicleDisturbance(const VehicleDisturbanceOptions& options, std::uint64_t seed);

  VehicleAttitude attitudeAt(double t_s) const;
  Eigen::Vector2d currentAt(double t_s) const;

  const VehicleDisturbanceOptions& options() const { return options_; }

 private:
  // sigma * sqrt(2/n) * sum_i sin(2 pi t / period_i + phase_i): standard deviation sigma.
  struct Wave {
    double angular_rate_radps = 0.0;
    double phase_rad = 0.0;
  };
  static double sum(const std::vector<Wave>& waves, double sigma, double t_s);

  VehicleDisturbanceOptions options_;
  Wave heave_;
  std::vector<Wave> drift_;
  std::vector<Wave> pitch_;
  std::vector<Wave> roll_;
  std::vector<Wave> current_x_;
  std::vector<Wave> current_y_;
};

}  // namespace tankside::core
