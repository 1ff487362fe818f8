#pragma once
// A simple pursuit controller that drives the vehicle through a scenario's waypoints in
// order: turn towards the current waypoint (proportional on the heading error), move forward
// at the cruise speed once roughly facing it, switch to the next within the tolerance, and
// slow down towards the last one, where the vehicle stops.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/sim/vehicle_model.h"

namespace tankside::core {

struct RouteFollowerOptions {
  double heading_gain_per_s = 1.2;     // commanded yaw rate per radian of heading error
  double waypoint_tolerance_m = 0.15;  // a waypoint closer than this is reached
  double slow_down_radius_m = 0.5;     // approach speed falls off linearly inside this radius
  double turn_in_place_rad = 0.8;      // beyond this heading error the vehicle only turns

  void check() const;
};

class RouteFollower {
 public:
  // cruise_speed_mps is clamped to the vehicle's maximum surge speed.
  RouteFollower(std::vector<Eigen::Vector2d> waypoints_m, double cruise_speed_mps,
                const VehicleOptions& vehicle, const RouteFollowerOptions& options = {});

  // The thruster command for this state; advances past reached waypoints.
  ThrustCommand command(const VehicleState& state);

  bool finished() const { return next_ >= waypoints_.size(); }
  std::size_t nextWaypoint() const { return next_; }

 private:
  std::vector<Eigen::Vector2d> waypoints_;
  double cruise_speed_mps_;
  VehicleOptions vehicle_;
  RouteFollowerOptions options_;
  std::size_t next_ = 0;
};

}  // namespace tankside::core
