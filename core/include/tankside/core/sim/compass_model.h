#pragma once
// The simulated compass: true heading plus a constant bias, white Gaussian noise and an
// optional magnetic disturbance near walls (steel reinforcement), which grows as the vehicle
// approaches a wall and depends on its heading the way hard-iron errors do.
//
// Radians, world frame, counter-clockwise from +x, wrapped to (-pi, pi].

#include <cstdint>

#include "tankside/core/model/pose2.h"
#include "tankside/core/sim/sim_random.h"

namespace tankside::core {

struct CompassOptions {
  double rate_hz = 20.0;
  double noise_sigma_rad = 0.017453292519943295;  // 1 degree
  double bias_rad = 0.0;
  double wall_disturbance_rad = 0.0;   // amplitude at the wall itself; 0 disables it
  double disturbance_range_m = 0.5;    // e-folding distance of the disturbance from the wall

  void check() const;
};

class CompassModel {
 public:
  CompassModel(const CompassOptions& options, std::uint64_t seed);

  // One reading for the true heading, `wall_distance_m` from the nearest wall.
  double measure(double true_heading_rad, double wall_distance_m);

  const CompassOptions& options() const { return options_; }

 private:
  CompassOptions options_;
  SimRandom random_;
  double disturbance_phase_rad_;
};

}  // namespace tankside::core
