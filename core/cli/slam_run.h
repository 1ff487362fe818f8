#pragma once
// One run of the whole pipeline over a log, as `tankside-cli slam` does it, and its result
// object: the wiring that `slam` prints and `compare` runs twice. Below it, the pieces that
// `slam`, `report` and `compare` share: their common options and the set-up of a headless
// run over a log (`report` feeds several filters from it, slam_run.cpp).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "tankside/core/model/pose2.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/event_source.h"
#include "tankside/core/pipeline/mission_log_source.h"
#include "tankside/core/pipeline/sensor_pipeline.h"

namespace tankside::cli {

// --params/--set, --known-ids, --init-from-truth and --seed N: the options of every
// headless run over a log.
std::vector<OptionSpec> logRunOptions();
// Throws UsageError (naming `command`) for a --seed that is not a whole number >= 0.
void checkSeedOption(const CommandLine& command_line, const std::string& command);
// Defines the core parameters in `registry` and applies --params/--set, then --seed as
// fastslam.seed.
void applyLogRunArguments(const CommandLine& command_line, core::ParameterRegistry& registry);

// A log opened for a headless run (unpaced) and the pipeline's options from `registry`, with
// the log's forward camera; the start is the origin, or the log's first truth pose with
// `init_from_truth`. `notes` says what had to be assumed. Throws what opening the log or the
// options throw.
struct LogRunSetUp {
  std::unique_ptr<core::MissionLogSource> source;
  core::SourceDescription description;
  core::Pose2 start;
  core::SensorPipelineOptions pipeline;
  std::vector<std::string> notes;
};
LogRunSetUp setUpLogRun(const std::string& input, const core::ParameterRegistry& registry, bool init_from_truth);
// After the run: a note for the log's `problems` (listed apart) and the perception's notes.
void addRunNotes(const std::vector<std::string>& problems, const core::SensorPipeline& pipeline,
                 std::vector<std::string>& notes);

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
