#include "tankside/core/sim/vehicle_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "tankside/core/sim/tank_geometry.h"

namespace tankside::core {

namespace {

void requirePositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("vehicle: ") + name + " must be positive and finite");
  }
}

}  // namespace

void VehicleOptions::check() const {
  requirePositive(max_surge_mps, "max_surge_mps");
  requirePositive(max_sway_mps, "max_sway_mps");
  requirePositive(max_yaw_rate_radps, "max_yaw_rate_radps");
  requirePositive(response_time_s, "response_time_s");
  requirePositive(hull_radius_m, "hull_radius_m");
  if (!current_mps.allFinite()) throw std::invalid_argument("vehicle: current_mps is not finite");
  if (!(std::abs(sway_from_surge) <= 1.0)) throw std::invalid_argument("vehicle: sway_from_surge must be in [-1, 1]");
  if (!(std::abs(yaw_from_surge) <= 1.0)) throw std::invalid_argument("vehicle: yaw_from_surge must be in [-1, 1]");
}

void VehicleOptions::makeClean() {
  sway_from_surge = 0.0;
  yaw_from_surge = 0.0;
}

VehicleModel::VehicleModel(const VehicleOptions& options, const TankGeometry* tank)
    : options_(options), tank_(tank) {
  options_.check();
}

VehicleState VehicleModel::step(const VehicleState& state, const ThrustCommand& command,
                                double dt_s, const Eigen::Vector2d& extra_current_mps) const {
  const double decay = std::exp(-dt_s / options_.response_time_s);
  auto respond = [decay](double now, double target) { return target + (now - target) * decay; };
  VehicleState next = state;
  const double surge = std::clamp(command.surge, -1.0, 1.0);
  next.surge_mps = respond(state.surge_mps, surge * options_.max_surge_mps);
  next.sway_mps = respond(state.sway_mps, (std::clamp(command.sway, -1.0, 1.0) + options_.sway_from_surge * surge) *
                                              options_.max_sway_mps);
  next.yaw_rate_radps = respond(state.yaw_rate_radps, (std::clamp(command.yaw_rate, -1.0, 1.0) +
                                                       options_.yaw_from_surge * surge) *
                                                          options_.max_yaw_rate_radps);

  const Pose2& pose = state.world_from_body;
  const double mid_theta = pose.theta() + 0.25 * (state.yaw_rate_radps + next.yaw_rate_radps) * dt_s;
  const Eigen::Vector2d body_velocity(0.5 * (state.surge_mps + next.surge_mps),
                                      0.5 * (state.sway_mps + next.sway_mps));
  const Eigen::Vector2d world_velocity =
      Eigen::Rotation2Dd(mid_theta) * body_velocity + options_.current_mps + extra_current_mps;
  const Eigen::Vector2d position = pose.translation() + world_velocity * dt_s;
  const double theta = pose.theta() + 0.5 * (state.yaw_rate_radps + next.yaw_rate_radps) * dt_s;

  if (tank_ != nullptr) {
    const double clearance = tank_->distanceToWalls(position);
    const bool blocked = !tank_->isInOpenWater(position) ||
                         (clearance < options_.hull_radius_m &&
                          clearance < tank_->distanceToWalls(pose.translation()));
    if (blocked) {
      next.world_from_body = Pose2(pose.x(), pose.y(), theta);
      next.surge_mps = 0.0;
      next.sway_mps = 0.0;
      return next;
    }
  }
  next.world_from_body = Pose2(position.x(), position.y(), theta);
  return next;
}

}  // namespace tankside::core
