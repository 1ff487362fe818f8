#pragma once
// The simulated compass: true heading plus a constant bias, white Gaussian noise, the
// deviation left by hard- and soft-iron (the vehicle's own steel and thruster magnets, a
// steel tank: an error that is a function of the heading, its first and second harmonics,
// with phases drawn from the seed), a bias that wanders slowly (a first-order Gauss-Markov
// process, e.g. temperature and battery currents), and an optional magnetic disturbance near
// walls (steel reinforcement), which grows as the vehicle approaches a wall and depends on its
// heading the way hard-iron errors do. Its latency (the reading describes the heading this
// long before its stamp) is applied by the simulated trial, which keeps the heading history.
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
  double hard_iron_rad = 0.07;         // amplitude of the once-per-turn deviation (4 degrees)
  double soft_iron_rad = 0.026;        // amplitude of the twice-per-turn deviation (1.5 degrees)
  double bias_walk_sigma_rad = 0.017;  // standard deviation of the wandering bias (1 degree)
  double bias_walk_time_s = 60.0;      // its correlation time
  double latency_s = 0.05;             // the reading describes the heading this long ago

  void check() const;
  void makeClean();  // no deviation, no wandering bias, no latency
  static CompassOptions clean() {
    CompassOptions options;
    options.makeClean();
    return options;
  }
};

class CompassModel {
 public:
  CompassModel(const CompassOptions& options, std::uint64_t seed);

  // One reading for the true heading, `wall_distance_m` from the nearest wall. Readings are
  // taken 1 / rate_hz apart (the wandering bias moves by that much time each).
  double measure(double true_heading_rad, double wall_distance_m);

  const CompassOptions& options() const { return options_; }

 private:
  CompassOptions options_;
  SimRandom random_;
  double disturbance_phase_rad_;
  double hard_iron_phase_rad_;
  double soft_iron_phase_rad_;
  SimRandom walk_random_{0};
  double bias_walk_rad_ = 0.0;
  bool first_reading_ = true;
};

}  // namespace tankside::core
