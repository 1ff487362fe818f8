#pragma once
// Every setting of a simulated trial in one place; built from the `sim.*` parameters by
// simOptionsFrom() (sim_parameters.h). The defaults reproduce the seed paper's conditions:
// 640x480 cameras at 30 Hz, 0.10 m laser baseline, a 1 degree compass at 20 Hz, a slow
// vehicle in clear water; and, unless made clean (sim.realism=clean), what makes a real trial
// hard: a vehicle that heaves, pitches and rolls and is pushed by currents and its own
// asymmetric thrusters, a compass with deviation, a wandering bias and latency, an uneven
// floor, a camera in turbid water, sensors whose timestamps jitter and frames that get lost.

#include <cstdint>

#include "tankside/core/sim/compass_model.h"
#include "tankside/core/sim/downward_camera_renderer.h"
#include "tankside/core/sim/floor_texture.h"
#include "tankside/core/sim/forward_camera_renderer.h"
#include "tankside/core/sim/route_follower.h"
#include "tankside/core/sim/vehicle_disturbance.h"
#include "tankside/core/sim/vehicle_model.h"

namespace tankside::core {

enum class SimControl { kRoute, kPilot };

struct SimOptions {
  std::uint64_t seed = 1;
  double duration_s = 0.0;          // 0: the scenario's own duration
  SimControl control = SimControl::kRoute;
  double cruise_speed_mps = 0.0;    // 0: the scenario's own cruise speed
  double truth_rate_hz = 100.0;
  double latency_s = 0.0;           // receive stamp minus capture stamp
  double pilot_timeout_s = 0.5;     // without a new pilot command for this long, thrust stops
  bool forward_enabled = true;
  bool downward_enabled = true;
  // Each camera frame and compass reading is captured this far (one sigma, Gaussian, cut at
  // three sigma) from the instant its stamp says: host-side timestamps of USB cameras and a
  // serial compass carry a few milliseconds of scheduling jitter.
  double timing_jitter_s = 0.004;
  // Each camera frame is lost with this probability (a USB or tether hiccup); its sequence
  // number is skipped, so the gap shows.
  double frame_drop_probability = 0.01;

  VehicleOptions vehicle;
  RouteFollowerOptions route;
  ForwardCameraOptions forward;
  DownwardCameraOptions downward;
  FloorTextureOptions floor;
  CompassOptions compass;
  VehicleDisturbanceOptions disturbance;

  // Every effect that today's clean simulator did not have switched off, each other setting
  // kept: a trial with clean options gives the same bytes as before those effects existed.
  void makeClean();
  static SimOptions clean() {
    SimOptions options;
    options.makeClean();
    return options;
  }

  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

}  // namespace tankside::core
