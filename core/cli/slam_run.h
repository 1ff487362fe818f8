#pragma once
// One run of the whole pipeline over a log, as `tankside-cli slam` does it, and its result
// object: the wiring that `slam` prints and `compare` runs twice.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tankside/core/params/parameter_registry.h"

namespace tankside::cli {

struct SlamRunRequest {
  std::vector<std::filesystem::path> inputs;  // that outputs must not overwrite
  bool known_ids = false;
  bool init_from_truth = false;
  std::optional<std::string> trajectory;  // CSV outputs, when wanted
  std::optional<std::string> map;
};

struct SlamRun {
  nlohmann::json result;  // the object `slam` prints ("notes" included)
  std::vector<std::string> problems;  // of the log, each skipped
  std::uint64_t events = 0;
};

// Runs `input` with the options built from `registry` (slam.filter, fastslam.seed, laser.*,
// vo.* ...). Throws what opening the log or the options throw.
SlamRun runSlamOnLog(const std::string& input, const core::ParameterRegistry& registry, const SlamRunRequest& request);

}  // namespace tankside::cli
