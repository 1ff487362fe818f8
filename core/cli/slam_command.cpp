#include <chrono>
#include <fstream>
#include <filesystem>
#include <sstream>
#include <ostream>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "input_files.h"
#include "log_problems.h"
#include "subcommands.h"
#include "tankside/core/eval/trajectory_metrics.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/model/input_file.h"
#include "tankside/core/model/output_file.h"
#include "tankside/core/pipeline/sensor_pipeline.h"
#include "tankside/core/pipeline/mission_log_source.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/slam/fast_slam.h"
#include "slam_run.h"
#include "trajectory_output.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli slam INPUT --filter ekf|fastslam|deadreckon [--params P.yaml]...\n"
    "                    [--set key=value]... [--known-ids] [--init-from-truth] [--seed N]\n"
    "                    [--trajectory OUT.csv] [--map OUT.csv]\n\n"
    "Runs localisation and mapping over INPUT and prints one JSON object:\n"
    "{\"filter\",\"steps\",\"landmarks\",\"runtime_s\",\"ate_rmse_m\",\"rmse_unaligned_m\",\n"
    " \"max_error_m\",\"final_error_m\",\"nees_mean\", ...}; a metric that cannot be computed\n"
    "(no truth in the log) is null. --known-ids uses the log's landmark ids (still gated\n"
    "against outliers); --init-from-truth starts at the log's first truth pose.\n"
    "--trajectory writes t,x,y,theta per filter step; --map writes id,x,y,sxx,sxy,syy.\n"
    "INPUT is a .rblog text log (odometry, headings, sightings, scans) or a .mcap mission log,\n"
    "whose images go through the whole pipeline: forward frames through the rangefinder\n"
    "(laser.*, with the log's forward camera calibration) to scans and corners, downward\n"
    "frames through the visual odometry (vo.*) to translations, with the compass. For a\n"
    "mission log \"pipeline\" reports the frames used and refused.\n";

void writeMap(const std::string& path, const core::Snapshot& snapshot,
              const std::vector<std::filesystem::path>& inputs) {
  std::ostringstream out;
  out.precision(10);
  out << "id,x,y,sxx,sxy,syy\n";
  for (const auto& l : snapshot.landmarks) {
    out << l.id << "," << l.position_m.x() << "," << l.position_m.y() << "," << l.covariance_m2(0, 0)
        << "," << l.covariance_m2(0, 1) << "," << l.covariance_m2(1, 1) << "\n";
  }
  core::writeOutputFile(path, out.str(), inputs, "map");
}

}  // namespace

SlamRun runSlamOnLog(const std::string& input, const core::ParameterRegistry& registry, const SlamRunRequest& request) {
  SlamRun outcome;
  nlohmann::json& result = outcome.result;
  const core::SlamRunOptions run_options = core::slamRunOptionsFrom(registry);
  const std::vector<std::filesystem::path>& inputs = request.inputs;
  for (const auto& [option, path] : {std::pair{"trajectory", request.trajectory}, std::pair{"map", request.map}}) {
    if (path) core::refuseOverwritingInputs(*path, inputs, option);
  }
  LogRunSetUp set_up = setUpLogRun(input, registry, request.init_from_truth);
  const std::unique_ptr<core::MissionLogSource>& source = set_up.source;
  std::vector<std::string> notes = std::move(set_up.notes);
  core::SensorPipelineOptions& pipeline_options = set_up.pipeline;
  pipeline_options.slam = run_options;
  pipeline_options.known_ids = request.known_ids;

  core::PipelineWorkerOptions headless;
  headless.publish = false;
  core::PipelineWorker worker(*source, pipeline_options, set_up.start, headless);
  const auto wall_start = std::chrono::steady_clock::now();
  worker.runToEnd([&](const core::SensorEvent&, const core::SensorPipeline&) { ++outcome.events; });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const core::SensorPipeline& pipeline = worker.pipeline();
  const core::SlamRunner& runner = pipeline.runner();
  outcome.problems = source->status().problems;
  const std::vector<std::string>& problems = outcome.problems;
  addRunNotes(problems, pipeline, notes);

  const auto& counts = runner.counts();
  if (counts.predictions == 0) notes.push_back("the log has no odometry: the pose never moved");
  if (counts.observation_sets == 0 && counts.scans == 0) notes.push_back("the log has no landmark sightings or scans");
  if (counts.scans > 0 && counts.corners == 0) notes.push_back("no corners were found in any scan");
  if (runner.truth().empty()) notes.push_back("the log has no truth: accuracy metrics are null");

  const core::TrajectoryMetrics metrics = core::evaluateTrajectory(runner.trajectory(), runner.truth());
  core::Snapshot snapshot;
  runner.filter().fillSnapshot(snapshot);

  if (request.trajectory) writeTrajectory(*request.trajectory, runner.trajectory(), inputs);
  if (request.map) writeMap(*request.map, snapshot, inputs);

  result["filter"] = run_options.filter;
  result["steps"] = runner.trajectory().size();
  result["landmarks"] = snapshot.landmarks.size();
  result["runtime_s"] = runner.filterSeconds();
  addTrajectoryMetrics(metrics, result);
  result["wall_time_s"] = wall_s;
  result["observations_used"] = counts.observations_used;
  result["observations_rejected"] = counts.observations_rejected;
  result["limits"] = {{"observations_beyond_limit", counts.observations_beyond_limit},
                      {"association_budget_exhausted_steps", counts.association_budget_exhausted},
                      {"landmarks_refused_at_limit", counts.landmarks_refused_at_limit}};
  if (const core::ConsistencyMonitor* monitor = runner.filter().consistencyMonitor()) {
    const core::ConsistencyCounts& c = monitor->counts();
    result["consistency"] = {{"state", core::consistencyStateName(monitor->state())},
                             {"nis_ratio", monitor->ratio()},
                             {"windows", c.windows},
                             {"overconfident_windows", c.overconfident},
                             {"pessimistic_windows", c.pessimistic},
                             {"recoveries", c.recoveries}};
  }
  if (counts.headings > 0) {
    result["compass"] = {{"readings", counts.headings},
                         {"refused", counts.headings_refused},
                         {"recoveries", counts.compass_recoveries}};
  }
  if (counts.scans_matched + counts.scan_matches_refused > 0) {
    result["scan_matching"] = {{"matched", counts.scans_matched},
                               {"refused", counts.scan_matches_refused},
                               {"overruled", counts.scan_matches_overruled},
                               {"runtime_s", runner.scanMatchingSeconds()}};
  }
  if (const auto* fast_slam = dynamic_cast<const core::FastSlam*>(&runner.filter());
      fast_slam != nullptr && run_options.fastslam.velocity_lag_sigma_s > 0.0) {
    result["velocity_lag_s"] = fast_slam->meanVelocityLag();
  }
  if (source->isMissionLog()) {
    const core::PerceptionCounts& p = pipeline.perception().counts();
    const core::VoCounts& vo = pipeline.perception().visualOdometry().counts();
    result["pipeline"] = {{"forward_frames", p.forward_frames},
                          {"forward_frames_refused", p.forward_frames_refused},
                          {"mean_valid_segments", p.forward_frames > 0 ? static_cast<double>(p.valid_segments) /
                                                                             static_cast<double>(p.forward_frames)
                                                                       : 0.0},
                          {"corners", counts.corners},
                          {"downward_frames", p.downward_frames},
                          {"downward_frames_refused", p.downward_frames_refused},
                          {"vo_increments", vo.increments},
                          {"vo_rejected", vo.rejected}};
  }
  result["problems"] = problems;
  result["skipped"] = {{"readings", counts.readings_skipped},
                       {"reasons", runner.skipReasons()},
                       {"sightings_beyond_landmark_limit", counts.sightings_beyond_landmark_limit}};
  if (counts.readings_skipped > 0) {
    notes.push_back(std::to_string(counts.readings_skipped) +
                    " readings skipped as unusable, the first: " + runner.skipReasons().front());
  }
  if (counts.sightings_beyond_landmark_limit > 0) {
    notes.push_back(std::to_string(counts.sightings_beyond_landmark_limit) +
                    " sightings left out: the map reached its limit of " +
                    std::to_string(runner.landmarkLimit()) + " landmarks");
  }
  result["notes"] = notes;
  return outcome;
}

int runSlamCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = logRunOptions();
  options.push_back({"--filter", true, false});
  options.push_back({"--trajectory", true, false});
  options.push_back({"--map", true, false});
  CommandLine command_line("slam", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(1, 1, "one INPUT file");
  const std::string input = command_line.positionals().front();
  if (!command_line.has("--filter")) throw UsageError("slam: --filter ekf|fastslam|deadreckon is required");
  checkSeedOption(command_line, "slam");

  core::ParameterRegistry registry;
  applyLogRunArguments(command_line, registry);
  registry.setFromText("slam.filter", *command_line.value("--filter"));
  SlamRunRequest request;
  request.inputs = inputFiles(command_line);
  request.known_ids = command_line.has("--known-ids");
  request.init_from_truth = command_line.has("--init-from-truth");
  request.trajectory = command_line.value("--trajectory");
  request.map = command_line.value("--map");
  const SlamRun run = runSlamOnLog(input, registry, request);
  out << run.result.dump() << "\n";
  for (const auto& n : run.result.at("notes")) err << "tankside-cli slam: " << core::excerpt(n.get<std::string>(), 300) << "\n";
  printProblems("slam", input, run.problems, err);
  if (run.events == 0 && !run.problems.empty()) {
    err << "tankside-cli slam: " << input << ": no event of the log could be read\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace tankside::cli
