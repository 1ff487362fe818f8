#include <algorithm>
#include <atomic>
#include <filesystem>
#include <mutex>
#include <ostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "eval_merge.h"
#include "eval_summary.h"
#include "number_arguments.h"
#include "parameter_arguments.h"
#include "subcommands.h"
#include "tankside/core/eval/trajectory_metrics.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/pipeline/sensor_pipeline.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/pipeline/simulated_trial_source.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/sim/simulated_trial.h"
#include "trajectory_output.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli eval --scenario NAME|FILE.yaml --seeds K [--first-seed S]\n"
    "                         [--filter ekf|fastslam|deadreckon]... [--duration S] [--jobs N]\n"
    "                         [--table] [--params P.yaml] [--set key=value]...\n"
    "       tankside-cli eval --merge RESULT.json... [--table]\n\n"
    "Monte-Carlo trials on the simulator: for each of K seeds (S, S+1, ...) the scenario is\n"
    "simulated and its frames run through the whole pipeline (rangefinder, visual odometry,\n"
    "compass, corners) into each filter given (default: all three; deadreckon is visual\n"
    "odometry with the compass as the heading, the seed paper's Fig. 27 baseline), all\n"
    "started at the scenario's start pose. Prints {\"scenario\",\"seeds\",\"first_seed\",\n"
    "\"filters\",\"parameters\" (the settings that differ from the defaults),\"runs\":[{\"seed\",\n"
    "\"filter\",\"ate_rmse_m\",\"rmse_unaligned_m\",\"max_error_m\",\"final_error_m\",\"nees_mean\",\n"
    "\"landmarks\",\"distance_m\",\"runtime_s\"}],\"summary\":{filter:{metric:{\"median\",\"worst\"}}}}\n"
    "or, with --table, a Markdown table of the summary. The sim.* parameters set the trial\n"
    "(sim.seed is replaced by each seed). --jobs runs seeds in parallel (results do not change).\n\n"
    "--merge combines the results of shards of one evaluation (same scenario, filters and\n"
    "parameters, disjoint seeds, e.g. run on many machines with --first-seed) into the result\n"
    "one run over all their seeds prints: the runs in seed order, the summary recomputed.\n";

struct Run {
  std::uint64_t seed = 0;
  std::string filter;
  core::TrajectoryMetrics metrics;
  std::size_t landmarks = 0;
  double distance_m = 0.0;
  double runtime_s = 0.0;
};

// One seed: one simulated trial through the pipeline, one perception stage feeding one
// runner per filter.
std::vector<Run> runSeed(const core::Scenario& scenario, core::SimOptions sim_options,
                         core::SensorPipelineOptions pipeline_options,
                         const std::vector<core::SlamRunOptions>& filters, std::uint64_t seed) {
  sim_options.seed = seed;
  core::SimulatedTrialSourceOptions pulled;
  pulled.real_time = false;
  core::SimulatedTrialSource source(scenario, sim_options, pulled);
  pipeline_options.perception.forward_camera = sim_options.forward.camera();
  pipeline_options.slam = filters.front();
  pipeline_options.more_filters.assign(filters.begin() + 1, filters.end());
  core::PipelineWorkerOptions headless;
  headless.publish = false;
  core::PipelineWorker worker(source, pipeline_options, scenario.start, headless);
  worker.runToEnd();
  const core::SensorPipeline& pipeline = worker.pipeline();
  std::vector<Run> runs;
  for (std::size_t i = 0; i < pipeline.filterCount(); ++i) {
    const core::SlamRunner& runner = pipeline.runner(i);
    Run run;
    run.seed = seed;
    run.filter = filters[i].filter;
    run.metrics = core::evaluateTrajectory(runner.trajectory(), runner.truth());
    core::Snapshot snapshot;
    runner.filter().fillSnapshot(snapshot);
    run.landmarks = snapshot.landmarks.size();
    run.distance_m = source.trial()->distanceTravelledM();
    run.runtime_s = runner.filterSeconds();
    runs.push_back(run);
  }
  return runs;
}

}  // namespace

int runEvalCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = parameterOptions();
  for (const char* name : {"--scenario", "--seeds", "--first-seed", "--duration", "--jobs"}) {
    options.push_back({name, true, false});
  }
  options.push_back({"--filter", true, true});
  options.push_back({"--table", false, false});
  options.push_back({"--merge", false, false});
  CommandLine command_line("eval", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  if (command_line.has("--merge")) {
    for (const char* name : {"--scenario", "--seeds", "--first-seed", "--duration", "--jobs", "--filter", "--params", "--set"}) {
      if (command_line.has(name)) throw UsageError(std::string("eval: --merge takes result files only, not ") + name);
    }
    command_line.requirePositionals(1, 1u << 20, "the eval results to merge");
    std::vector<std::filesystem::path> files(command_line.positionals().begin(), command_line.positionals().end());
    const nlohmann::json merged = mergeEvalResults(files);
    if (command_line.has("--table")) {
      writeEvalTable(merged, out);
    } else {
      out << merged.dump() << "\n";
    }
    return kExitOk;
  }
  command_line.requirePositionals(0, 0, "no positional arguments");
  const auto scenario_name = command_line.value("--scenario");
  if (!scenario_name) throw UsageError("eval: --scenario NAME|FILE.yaml is required");
  auto count = [&](const char* name, long fallback, long low, long high) {
    return wholeNumberOption(command_line, "eval", name, fallback, low, high);
  };

  if (!command_line.value("--seeds")) throw UsageError("eval: --seeds K is required");
  const long seeds = count("--seeds", 1, 1, 10000);
  const long first_seed = count("--first-seed", 1, 0, 1L << 40);
  const long jobs = count("--jobs", 1, 1, 64);
  std::vector<std::string> filter_names = command_line.values("--filter");
  if (filter_names.empty()) filter_names = {"ekf", "fastslam", "deadreckon"};
  for (const auto& f : filter_names) {
    if (f != "ekf" && f != "fastslam" && f != "deadreckon") {
      throw UsageError("eval: --filter '" + f + "' is not ekf, fastslam or deadreckon");
    }
  }

  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  applyParameterArguments(command_line, registry);
  if (const auto duration = command_line.value("--duration")) registry.setFromText("sim.duration_s", *duration);
  const core::SimOptions sim_options = core::simOptionsFrom(registry);
  const core::SensorPipelineOptions pipeline_options = core::sensorPipelineOptionsFrom(registry);
  std::vector<core::SlamRunOptions> filters;
  for (const auto& f : filter_names) {
    registry.setFromText("slam.filter", f);
    core::SlamRunOptions run = core::slamRunOptionsFrom(registry);
    // Dead reckoning is the seed paper's: the compass gives the heading outright.
    if (f == "deadreckon") run.compass_use = core::CompassUse::kControl;
    filters.push_back(run);
  }
  const core::Scenario scenario = core::loadScenarioFile(core::resolveScenario(*scenario_name, core::bundledScenarioDirectories()));

  std::vector<std::vector<Run>> per_seed(static_cast<std::size_t>(seeds));
  std::vector<std::string> failures;
  std::mutex failures_mutex;
  std::atomic<long> next{0};
  auto work = [&] {
    for (long i = next++; i < seeds; i = next++) {
      try {
        per_seed[static_cast<std::size_t>(i)] =
            runSeed(scenario, sim_options, pipeline_options, filters, static_cast<std::uint64_t>(first_seed + i));
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(failures_mutex);
        failures.push_back("seed " + std::to_string(first_seed + i) + ": " + e.what());
      }
    }
  };
  std::vector<std::thread> threads;
  for (long j = 1; j < std::min(jobs, seeds); ++j) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (!failures.empty()) {
    std::sort(failures.begin(), failures.end());
    err << "tankside-cli eval: " << failures.front() << "\n";
    return kExitBadInput;
  }

  nlohmann::json runs = nlohmann::json::array();
  for (const auto& seed_runs : per_seed) {
    for (const Run& run : seed_runs) {
      nlohmann::json j = {{"seed", run.seed}, {"filter", run.filter}};
      addTrajectoryMetrics(run.metrics, j);
      j["landmarks"] = run.landmarks;
      j["distance_m"] = run.distance_m;
      j["runtime_s"] = run.runtime_s;
      runs.push_back(j);
    }
  }
  // What the runs were made with beyond the defaults, so that shards can be merged safely.
  nlohmann::json parameters = nlohmann::json::object();
  for (const core::ParameterSpec& spec : registry.specs()) {
    if (spec.name == "sim.seed" || spec.name == "slam.filter") continue;
    const core::ParameterValue value = registry.value(spec.name);
    if (value != spec.default_value) parameters[spec.name] = core::formatParameterValue(value);
  }
  const nlohmann::json result = evalResult(scenario.name, seeds, first_seed, filter_names, parameters, runs);
  if (command_line.has("--table")) {
    writeEvalTable(result, out);
  } else {
    out << result.dump() << "\n";
  }
  return kExitOk;
}

}  // namespace tankside::cli
