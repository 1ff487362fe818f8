#include "tankside/core/sim/scenario_loader.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sim_test_scenarios.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/sim/tank_geometry.h"

namespace tankside::core {
namespace {

std::string refusal(const std::string& text) {
  try {
    parseScenario(text, "tank.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "scenario was accepted:\n" << text;
  return {};
}

constexpr const char* kRoute =
    "start: {x_m: 1.0, y_m: 1.0}\n"
    "route:\n"
    "  waypoints: [[2.0, 1.0]]\n";

TEST(ScenarioLoader, ParsesAWellFormedFile) {
  const Scenario s = parseScenario(
      "name: square\n"
      "walls: [[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]\n"
      "pillars:\n"
      "  - [[2, 2], [2.5, 2], [2.5, 2.5], [2, 2.5], [2, 2]]\n"
      "start: {x_m: 1.0, y_m: 0.5, theta_rad: 0.25}\n"
      "route:\n"
      "  cruise_speed_mps: 0.2\n"
      "  waypoints: [[3, 0.5], [3, 2.5]]\n"
      "duration_s: 42\n",
      "dir/square-tank.yaml");
  EXPECT_EQ(s.name, "square");
  ASSERT_EQ(s.walls_m.size(), 4u) << "the closing vertex is dropped";
  EXPECT_EQ(s.pillars_m.size(), 1u);
  EXPECT_DOUBLE_EQ(s.start.theta(), 0.25);
  EXPECT_DOUBLE_EQ(s.start.y(), 0.5);
  EXPECT_EQ(s.waypoints_m.size(), 2u);
  EXPECT_DOUBLE_EQ(s.cruise_speed_mps, 0.2);
  EXPECT_DOUBLE_EQ(s.duration_s, 42.0);
}

TEST(ScenarioLoader, NameDefaultsToTheFileStem) {
  const Scenario s = parseScenario(std::string("walls: [[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]\n") + kRoute,
                                   "some/where/my-tank.yaml");
  EXPECT_EQ(s.name, "my-tank");
}

TEST(ScenarioLoader, RefusesAnOpenPolygonNamingFileAndLine) {
  const std::string e = refusal(std::string("name: open\n"
                                            "walls:\n"
                                            "  - [0, 0]\n"
                                            "  - [4, 0]\n"
                                            "  - [4, 3]\n"
                                            "  - [0, 3]\n") + kRoute);
  EXPECT_EQ(e.rfind("tank.yaml:3: walls: the polygon is open", 0), 0u) << e;
}

TEST(ScenarioLoader, RefusesASelfIntersectingWallNamingTheCrossingEdge) {
  // A bow tie: edge 1 (0,0)-(4,3) crosses edge 3 (4,0)-(0,3).
  const std::string e = refusal(std::string("walls:\n"
                                            "  - [0, 0]\n"
                                            "  - [4, 3]\n"
                                            "  - [4, 0]\n"
                                            "  - [0, 3]\n"
                                            "  - [0, 0]\n") + kRoute);
  EXPECT_NE(e.find("tank.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("intersects itself"), std::string::npos) << e;
  EXPECT_NE(e.find("edge 1 crosses edge 3"), std::string::npos) << e;
}

TEST(ScenarioLoader, RefusesASelfIntersectingPillar) {
  const std::string e = refusal(std::string("walls: [[0, 0], [6, 0], [6, 6], [0, 6], [0, 0]]\n"
                                            "pillars:\n"
                                            "  - [[3, 3], [4, 4], [4, 3], [3, 4], [3, 3]]\n") + kRoute);
  EXPECT_EQ(e.rfind("tank.yaml:3: pillar 1: the polygon intersects itself", 0), 0u) << e;
}

TEST(ScenarioLoader, RefusesFewerThanThreeVertices) {
  const std::string e = refusal(std::string("walls: [[0, 0], [4, 0], [0, 0]]\n") + kRoute);
  EXPECT_EQ(e.rfind("tank.yaml:1: walls: 2 vertices; a closed wall needs at least 3", 0), 0u) << e;
}

TEST(ScenarioLoader, RefusesUnknownKeysWithTheirLine) {
  const std::string e = refusal(std::string("walls: [[0, 0], [4, 0], [4, 3], [0, 0]]\n"
                                            "colour: blue\n") + kRoute);
  EXPECT_EQ(e.rfind("tank.yaml:2: unknown key 'colour'", 0), 0u) << e;
  const std::string nested = refusal(
      "walls: [[0, 0], [4, 0], [4, 3], [0, 0]]\n"
      "start: {x_m: 1.0, y_m: 1.0, heading: 2}\n");
  EXPECT_EQ(nested.rfind("tank.yaml:2: unknown key 'heading' in start", 0), 0u) << nested;
}

TEST(ScenarioLoader, RefusesAStartOrWaypointInsideAWall) {
  const std::string start = refusal(
      "walls: [[0, 0], [4, 0], [4, 3], [0, 0]]\n"
      "start: {x_m: 1.0, y_m: 2.5}\n");
  EXPECT_NE(start.find("tank.yaml:2: start is not in open water"), std::string::npos) << start;
  const std::string waypoint = refusal(
      "walls: [[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]\n"
      "start: {x_m: 1.0, y_m: 1.0}\n"
      "route:\n"
      "  waypoints:\n"
      "    - [2, 1]\n"
      "    - [9, 1]\n");
  EXPECT_EQ(waypoint.rfind("tank.yaml:6: waypoint 2 is not in open water", 0), 0u) << waypoint;
}

TEST(ScenarioLoader, RefusesBadNumbersAndYamlSyntax) {
  EXPECT_NE(refusal("walls: [[0, 0], [4, zero], [4, 3], [0, 0]]\n").find("'zero' is not a number"),
            std::string::npos);
  EXPECT_NE(refusal("walls: [[0, 0], [4, 0]\n").find("YAML syntax"), std::string::npos);
  EXPECT_NE(refusal("- just\n- a list\n").find("a scenario is a mapping"), std::string::npos);
}

// A coordinate of 1e308 was blamed on a crossing of edges; a heading of 1e300 rad, a speed of
// 1e308 m/s and a duration of 1e308 s were taken.
TEST(ScenarioLoader, RefusesNumbersBeyondTheStatedLimitNamingTheField) {
  const std::string walls = "walls: [[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]\n";
  const std::string far = refusal("walls: [[0, 0], [1e308, 0], [4, 3], [0, 0]]\n");
  EXPECT_NE(far.find("tank.yaml:1: walls vertex 2 x: 1e308 is beyond the limit of 1e6"), std::string::npos) << far;
  const std::string turn = refusal(walls + "start: {x_m: 1.0, y_m: 1.0, theta_rad: 1e300}\n");
  EXPECT_NE(turn.find("start theta_rad: 1e300 is beyond the limit of 1e6"), std::string::npos) << turn;
  const std::string fast = refusal(walls + "start: {x_m: 1.0, y_m: 1.0}\n"
                                   "route: {cruise_speed_mps: 1e308, waypoints: [[2.0, 1.0]]}\n");
  EXPECT_NE(fast.find("route cruise_speed_mps: 1e308 is beyond the limit"), std::string::npos) << fast;
  const std::string slow = refusal(walls + kRoute + "duration_s: 1e308\n");
  EXPECT_NE(slow.find("duration_s: 1e308 is beyond the limit"), std::string::npos) << slow;
  const std::string token = refusal(walls + "start: {x_m: " + std::string(100000, '7') + "x, y_m: 1.0}\n");
  EXPECT_LT(token.size(), 200u) << token.substr(0, 300);
}

// A closed ring of `count` distinct vertices on a circle, as a YAML flow list.
std::string circle(double cx, double cy, double radius, int count) {
  std::string ring = "[";
  for (int i = 0; i <= count; ++i) {
    const double a = 2.0 * M_PI * (i % count) / count;
    ring += (i ? ", [" : "[") + std::to_string(cx + radius * std::cos(a)) + ", " +
            std::to_string(cy + radius * std::sin(a)) + "]";
  }
  return ring + "]";
}

// A 7.6 MB wall of 400000 vertices cost 666 MB and 16 s before it was refused as open; closed,
// its self-intersection check compares every edge with every other.
TEST(ScenarioLoader, RefusesMoreVerticesOrWaypointsThanTheStatedLimit) {
  EXPECT_NO_THROW(parseScenario("walls: " + circle(2, 2, 2, 1900) + "\n" + kRoute, "tank.yaml"));
  const std::string wall = refusal("walls: " + circle(2, 2, 2, 2001) + "\n" + kRoute);
  EXPECT_NE(wall.find("tank.yaml:1: walls: 2002 vertices; a scenario holds at most 2000 over its walls and pillars"),
            std::string::npos) << wall;
  const std::string pillar = refusal("walls: " + circle(2, 2, 2, 1900) + "\npillars:\n  - " +
                                     circle(3.2, 2, 0.3, 200) + "\n" + kRoute);
  EXPECT_NE(pillar.find("pillar 1: 201 vertices; a scenario holds at most 2000"), std::string::npos) << pillar;
  std::string waypoints = "walls: [[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]\nstart: {x_m: 1.0, y_m: 1.0}\n"
                          "route:\n  waypoints: [";
  for (int i = 0; i < 2001; ++i) waypoints += (i ? ", " : "") + std::string(i % 2 ? "[2, 1]" : "[1, 2]");
  const std::string route = refusal(waypoints + "]\n");
  EXPECT_NE(route.find("route waypoints: 2001 waypoints, beyond the limit of 2000"), std::string::npos) << route;
}

TEST(ScenarioLoader, RefusesPillarsOutsideOrOverlapping) {
  const std::string outside = refusal(std::string("walls: [[0, 0], [6, 0], [6, 6], [0, 6], [0, 0]]\n"
                                                  "pillars:\n"
                                                  "  - [[5, 5], [7, 5], [7, 7], [5, 7], [5, 5]]\n") + kRoute);
  EXPECT_NE(outside.find("pillar 1 is not entirely inside the wall"), std::string::npos) << outside;
}

TEST(ScenarioLoader, ResolvesNamesAgainstDirectoriesAndAcceptsPaths) {
  const auto dir = test::scenarioDirectory();
  EXPECT_EQ(resolveScenario("pool", {"/nonexistent", dir}), dir / "pool.yaml");
  EXPECT_EQ(resolveScenario((dir / "pool.yaml").string(), {}), dir / "pool.yaml");
  try {
    resolveScenario("atlantis", {dir});
    ADD_FAILURE() << "unknown scenario resolved";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("atlantis"), std::string::npos);
  }
}

TEST(BundledScenarios, AllLoadAndHaveTheirShapes) {
  const Scenario room = test::bundledScenario("paper-room");
  EXPECT_NEAR(std::abs(signedArea(room.walls_m)), 3.5 * 3.0, 1e-9);
  const Scenario pool = test::bundledScenario("pool");
  EXPECT_NEAR(std::abs(signedArea(pool.walls_m)), 8.0 * 4.0, 1e-9);
  const Scenario l_tank = test::bundledScenario("l-tank");
  EXPECT_EQ(l_tank.pillars_m.size(), 2u);
  const TankGeometry l_geometry(l_tank);
  int convex = 0;
  for (const auto& c : l_geometry.corners()) convex += c.kind == CornerKind::kConvex;
  EXPECT_EQ(convex, 1 + 8) << "the L's inner corner and the pillars' corners stick out";
  const TankGeometry cistern(test::bundledScenario("cistern"));
  int shallow = 0;
  for (const auto& c : cistern.corners()) shallow += c.open_angle_rad > degreesToRadians(150.0);
  EXPECT_GE(shallow, 2) << "the cistern has corners that are hard to see";
}

}  // namespace
}  // namespace tankside::core
