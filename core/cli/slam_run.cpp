#include "slam_run.h"

#include <limits>

#include "number_arguments.h"
#include "parameter_arguments.h"
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::cli {

std::vector<OptionSpec> logRunOptions() {
  std::vector<OptionSpec> options = parameterOptions();
  options.push_back({"--known-ids", false, false});
  options.push_back({"--init-from-truth", false, false});
  options.push_back({"--seed", true, false});
  return options;
}

void checkSeedOption(const CommandLine& command_line, const std::string& command) {
  static_cast<void>(wholeNumberOption(command_line, command, "--seed", 0, 0, std::numeric_limits<long>::max()));
}

void applyLogRunArguments(const CommandLine& command_line, core::ParameterRegistry& registry) {
  core::defineCoreParameters(registry);
  applyParameterArguments(command_line, registry);
  if (const auto seed = command_line.value("--seed")) registry.setFromText("fastslam.seed", *seed);
}

LogRunSetUp setUpLogRun(const std::string& input, const core::ParameterRegistry& registry, bool init_from_truth) {
  LogRunSetUp run;
  core::MissionLogSourceOptions unpaced;
  unpaced.paced = false;
  run.source = core::MissionLogSource::open(input, unpaced);
  run.description = run.source->describe();
  if (init_from_truth) {
    if (run.description.initial_pose) {
      run.start = *run.description.initial_pose;
    } else {
      run.notes.emplace_back("--init-from-truth: the log has no truth; started at the origin");
    }
  }
  run.pipeline = core::sensorPipelineOptionsFrom(registry);
  if (run.description.forward_camera) {
    run.pipeline.perception.forward_camera = *run.description.forward_camera;
  } else if (run.source->isMissionLog()) {
    run.notes.emplace_back("the log has no forward camera calibration: the simulated vehicle's camera is assumed");
  }
  return run;
}

void addRunNotes(const std::vector<std::string>& problems, const core::SensorPipeline& pipeline,
                 std::vector<std::string>& notes) {
  if (!problems.empty()) {
    notes.push_back(std::to_string(problems.size()) +
                    " problems in the log, listed in \"problems\"; what they touched was skipped");
  }
  for (const auto& n : pipeline.perception().notes()) notes.push_back(n);
}

}  // namespace tankside::cli
