#pragma once
// Scenarios built in code for the simulator tests, and where the bundled ones live.

#include <filesystem>
#include <string>

#include "tankside/core/sim/scenario.h"
#include "tankside/core/sim/scenario_loader.h"

namespace tankside::core::test {

// An axis-aligned box room [0, width] x [0, height] with the vehicle at `start`.
inline Scenario boxScenario(double width_m, double height_m, const Pose2& start) {
  Scenario s;
  s.name = "box";
  s.walls_m = {{0.0, 0.0}, {width_m, 0.0}, {width_m, height_m}, {0.0, height_m}};
  s.start = start;
  s.duration_s = 10.0;
  return s;
}

inline std::filesystem::path scenarioDirectory() {
  return std::filesystem::path(TANKSIDE_SOURCE_DIR) / "resources" / "scenarios";
}

inline Scenario bundledScenario(const std::string& name) {
  return loadScenarioFile(scenarioDirectory() / (name + ".yaml"));
}

}  // namespace tankside::core::test
