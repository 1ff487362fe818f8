#pragma once
// Planar vehicle dynamics: surge, sway and yaw rate, each a first-order response to its
// thruster command (thrust against linear drag, time constant = mass / drag), plus an optional
// slow world-frame water current that carries the vehicle along.
//
// World frame for the pose and the current; body frame (+x forward, +y left) for velocities.

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"

namespace tankside::core {

class TankGeometry;

struct VehicleOptions {
  double max_surge_mps = 0.2;        // steady speed at full forward thrust
  double max_sway_mps = 0.1;         // steady speed at full lateral thrust
  double max_yaw_rate_radps = 0.6;   // steady yaw rate at full turning thrust
  double response_time_s = 0.8;      // first-order time constant of all three axes
  Eigen::Vector2d current_mps = Eigen::Vector2d::Zero();  // world frame
  double hull_radius_m = 0.2;        // closer to a wall than this, the vehicle is stopped
  // Thruster asymmetry: unequal port and starboard thrusters and a hull that is not quite
  // symmetric turn part of a surge command into sway and yaw (fractions of the full sway
  // speed and yaw rate per unit surge command).
  double sway_from_surge = 0.03;
  double yaw_from_surge = 0.02;

  void check() const;
  void makeClean();  // symmetric thrusters
  static VehicleOptions clean() {
    VehicleOptions options;
    options.makeClean();
    return options;
  }
};

// Normalised thruster commands, each in [-1, 1] (clamped).
struct ThrustCommand {
  double surge = 0.0;
  double sway = 0.0;     // + to the left
  double yaw_rate = 0.0;  // + counter-clockwise
};

struct VehicleState {
  Pose2 world_from_body{};
  double surge_mps = 0.0;
  double sway_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

class VehicleModel {
 public:
  // `tank` may be null (open water); otherwise it must outlive the model.
  VehicleModel(const VehicleOptions& options, const TankGeometry* tank);

  // Advances by dt_s (> 0, small: the simulator uses 1 ms). The velocity response is
  // integrated exactly; the pose with the mid-step velocity. A step that would bring the hull
  // closer to a wall than hull_radius_m is not taken and the body velocities drop to zero
  // (the vehicle bumps and stops), so a pilot cannot drive through walls.
  // `extra_current_mps` (world frame) adds to the options' steady current.
  VehicleState step(const VehicleState& state, const ThrustCommand& command, double dt_s,
                    const Eigen::Vector2d& extra_current_mps = Eigen::Vector2d::Zero()) const;

  const VehicleOptions& options() const { return options_; }

 private:
  VehicleOptions options_;
  const TankGeometry* tank_;
};

}  // namespace tankside::core
