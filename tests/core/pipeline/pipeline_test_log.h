#pragma once
// A short simulated trial written as a mission log, shared by the pipeline tests.

#include <filesystem>
#include <string>

#include "../sim/sim_test_scenarios.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/sim/simulated_trial.h"

namespace tankside::core::test {

inline std::string simulatedMissionLog(const std::string& name, double duration_s, std::uint64_t seed) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tankside-pipeline-tests";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (name + ".mcap")).string();
  SimOptions sim = SimOptions::clean();
  sim.duration_s = duration_s;
  sim.seed = seed;
  SimulatedTrial trial(bundledScenario("paper-room"), sim);
  log::MissionRecorder recorder(path, {});
  while (auto e = trial.next()) recorder.record(e->event);
  recorder.close();
  return path;
}

}  // namespace tankside::core::test
