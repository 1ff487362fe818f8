#include "tankside/core/sim/route_follower.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tankside/core/model/angle.h"

namespace tankside::core {

void RouteFollowerOptions::check() const {
  if (!(heading_gain_per_s > 0.0)) throw std::invalid_argument("route: heading_gain_per_s must be positive");
  if (!(waypoint_tolerance_m > 0.0)) throw std::invalid_argument("route: waypoint_tolerance_m must be positive");
  if (!(slow_down_radius_m > 0.0)) throw std::invalid_argument("route: slow_down_radius_m must be positive");
  if (!(turn_in_place_rad > 0.0 && turn_in_place_rad <= kPi)) {
    throw std::invalid_argument("route: turn_in_place_rad must be in (0, pi]");
  }
}

RouteFollower::RouteFollower(std::vector<Eigen::Vector2d> waypoints_m, double cruise_speed_mps,
                             const VehicleOptions& vehicle, const RouteFollowerOptions& options)
    : waypoints_(std::move(waypoints_m)),
      cruise_speed_mps_(std::min(cruise_speed_mps, vehicle.max_surge_mps)),
      vehicle_(vehicle),
      options_(options) {
  options_.check();
  if (!(cruise_speed_mps_ > 0.0)) throw std::invalid_argument("route: cruise speed must be positive");
}

ThrustCommand RouteFollower::command(const VehicleState& state) {
  const Eigen::Vector2d position = state.world_from_body.translation();
  while (!finished() && (waypoints_[next_] - position).norm() < options_.waypoint_tolerance_m) {
    ++next_;
  }
  if (finished()) return {};
  const Eigen::Vector2d to_target = waypoints_[next_] - position;
  const double heading_error =
      wrapAngle(std::atan2(to_target.y(), to_target.x()) - state.world_from_body.theta());
  ThrustCommand command;
  command.yaw_rate = std::clamp(options_.heading_gain_per_s * heading_error / vehicle_.max_yaw_rate_radps,
                                -1.0, 1.0);
  double speed = 0.0;
  if (std::abs(heading_error) < options_.turn_in_place_rad) {
    speed = cruise_speed_mps_ * std::cos(heading_error);
    if (next_ + 1 == waypoints_.size()) {
      speed *= std::min(1.0, to_target.norm() / options_.slow_down_radius_m);
    }
  }
  command.surge = speed / vehicle_.max_surge_mps;
  return command;
}

}  // namespace tankside::core
