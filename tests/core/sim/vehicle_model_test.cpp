#include "tankside/core/sim/vehicle_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim_test_scenarios.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/sim/route_follower.h"
#include "tankside/core/sim/tank_geometry.h"

namespace tankside::core {
namespace {

VehicleState run(const VehicleModel& model, VehicleState state, const ThrustCommand& command,
                 double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / 0.001));
  for (int i = 0; i < steps; ++i) state = model.step(state, command, 0.001);
  return state;
}

TEST(VehicleModel, SpeedFollowsAFirstOrderResponse) {
  VehicleOptions options = VehicleOptions::clean();
  options.max_surge_mps = 0.2;
  options.response_time_s = 0.5;
  const VehicleModel model(options, nullptr);
  const VehicleState after_tau = run(model, {}, {1.0, 0.0, 0.0}, 0.5);
  EXPECT_NEAR(after_tau.surge_mps, 0.2 * (1.0 - std::exp(-1.0)), 1e-9);
  const VehicleState steady = run(model, {}, {1.0, 0.0, 0.0}, 10.0);
  EXPECT_NEAR(steady.surge_mps, 0.2, 1e-6);
  // Distance: integral of 0.2 (1 - exp(-t / 0.5)) over 10 s.
  EXPECT_NEAR(steady.world_from_body.x(), 0.2 * (10.0 - 0.5 * (1.0 - std::exp(-20.0))), 1e-6);
  EXPECT_NEAR(steady.world_from_body.y(), 0.0, 1e-12);
  const VehicleState coasted = run(model, steady, {}, 3.0);
  EXPECT_LT(coasted.surge_mps, 0.2 * std::exp(-5.9)) << "drag stops it without thrust";
}

TEST(VehicleModel, SwayAndYawFollowTheirCommands) {
  VehicleOptions options = VehicleOptions::clean();
  const VehicleModel model(options, nullptr);
  VehicleState start;
  start.world_from_body = Pose2(0.0, 0.0, kPi / 2);
  const VehicleState s = run(model, start, {0.0, -1.0, 0.5}, 20.0);
  EXPECT_NEAR(s.sway_mps, -options.max_sway_mps, 1e-6);
  EXPECT_NEAR(s.yaw_rate_radps, 0.5 * options.max_yaw_rate_radps, 1e-6);
  // Commands beyond +-1 are clamped.
  const VehicleState clamped = run(model, {}, {5.0, 0.0, 0.0}, 20.0);
  EXPECT_NEAR(clamped.surge_mps, options.max_surge_mps, 1e-6);
}

TEST(VehicleModel, CurrentCarriesTheVehicle) {
  VehicleOptions options = VehicleOptions::clean();
  options.current_mps = {0.01, -0.02};
  const VehicleModel model(options, nullptr);
  const VehicleState s = run(model, {}, {}, 10.0);
  EXPECT_NEAR(s.world_from_body.x(), 0.1, 1e-9);
  EXPECT_NEAR(s.world_from_body.y(), -0.2, 1e-9);
}

TEST(VehicleModel, StopsAtAWallInsteadOfPassingThrough) {
  const TankGeometry tank(test::boxScenario(3.0, 3.0, Pose2(1.5, 1.5, 0.0)));
  VehicleOptions options = VehicleOptions::clean();
  options.hull_radius_m = 0.2;
  const VehicleModel model(options, &tank);
  VehicleState state;
  state.world_from_body = Pose2(1.5, 1.5, 0.0);
  state = run(model, state, {1.0, 0.0, 0.0}, 60.0);  // would travel 12 m in open water
  EXPECT_GT(state.world_from_body.x(), 2.7);
  EXPECT_LE(state.world_from_body.x(), 2.8 + 1e-9);
  EXPECT_TRUE(tank.isInOpenWater(state.world_from_body.translation()));
}

TEST(VehicleModel, RefusesBadOptions) {
  VehicleOptions options = VehicleOptions::clean();
  options.response_time_s = 0.0;
  EXPECT_THROW(VehicleModel(options, nullptr), std::invalid_argument);
}

TEST(RouteFollower, ReachesEveryWaypointInOrder) {
  const TankGeometry tank(test::boxScenario(5.0, 5.0, Pose2(1.0, 1.0, 0.0)));
  VehicleOptions vehicle;
  const VehicleModel model(vehicle, &tank);
  const std::vector<Eigen::Vector2d> waypoints = {{4.0, 1.0}, {4.0, 4.0}, {1.0, 2.5}};
  RouteFollower follower(waypoints, 0.15, vehicle);
  VehicleState state;
  state.world_from_body = Pose2(1.0, 1.0, kPi);  // starts facing away from the route
  std::vector<double> closest(waypoints.size(), 1e9);
  std::size_t last_index = 0;
  for (int i = 0; i < 200000 && !follower.finished(); ++i) {
    EXPECT_GE(follower.nextWaypoint(), last_index) << "waypoints are taken in order";
    last_index = follower.nextWaypoint();
    state = model.step(state, follower.command(state), 0.001);
    for (std::size_t w = 0; w < waypoints.size(); ++w) {
      closest[w] = std::min(closest[w], (state.world_from_body.translation() - waypoints[w]).norm());
    }
  }
  ASSERT_TRUE(follower.finished());
  for (std::size_t w = 0; w < waypoints.size(); ++w) EXPECT_LT(closest[w], 0.15) << "waypoint " << w;
  EXPECT_EQ(follower.command(state).surge, 0.0) << "stops at the end";
}

}  // namespace
}  // namespace tankside::core
