#include <chrono>
#include <fstream>
#include <ostream>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "parameter_arguments.h"
#include "subcommands.h"
#include "tankside/core/eval/trajectory_metrics.h"
#include "slam_input.h"
#include "tankside/core/params/core_parameters.h"
#include "tankside/core/pipeline/sensor_pipeline.h"
#include "tankside/core/slam/fast_slam.h"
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

void writeMap(const std::string& path, const core::Snapshot& snapshot) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(10);
  out << "id,x,y,sxx,sxy,syy\n";
  for (const auto& l : snapshot.landmarks) {
    out << l.id << "," << l.position_m.x() << "," << l.position_m.y() << "," << l.covariance_m2(0, 0)
        << "," << l.covariance_m2(0, 1) << "," << l.covariance_m2(1, 1) << "\n";
  }
  if (!out) throw std::runtime_error("error writing " + path);
}

}  // namespace

int runSlamCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = parameterOptions();
  options.push_back({"--filter", true, false});
  options.push_back({"--known-ids", false, false});
  options.push_back({"--init-from-truth", false, false});
  options.push_back({"--seed", true, false});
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
  if (const auto seed = command_line.value("--seed")) {
    try {
      static_cast<void>(std::stoull(*seed));
    } catch (const std::exception&) {
      throw UsageError("slam: --seed '" + *seed + "' is not a whole number >= 0");
    }
  }

  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  applyParameterArguments(command_line, registry);
  registry.setFromText("slam.filter", *command_line.value("--filter"));
  if (const auto seed = command_line.value("--seed")) registry.setFromText("fastslam.seed", *seed);
  const core::SlamRunOptions run_options = core::slamRunOptionsFrom(registry);

  SlamInput source = SlamInput::open(input);
  nlohmann::json notes = nlohmann::json::array();
  core::Pose2 start;
  if (command_line.has("--init-from-truth")) {
    if (source.firstTruth()) {
      start = *source.firstTruth();
    } else {
      notes.push_back("--init-from-truth: the log has no truth; started at the origin");
    }
  }
  core::SensorPipelineOptions pipeline_options = core::sensorPipelineOptionsFrom(registry);
  pipeline_options.slam = run_options;
  pipeline_options.known_ids = command_line.has("--known-ids");
  if (source.forwardCamera()) {
    pipeline_options.perception.forward_camera = *source.forwardCamera();
  } else if (source.isMissionLog()) {
    notes.push_back("the log has no forward camera calibration: the simulated vehicle's camera is assumed");
  }

  core::SensorPipeline pipeline(pipeline_options, start);
  const auto wall_start = std::chrono::steady_clock::now();
  source.forEach([&](core::SensorEvent&& e) {
    pipeline.process(e);
    return true;
  });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const core::SlamRunner& runner = pipeline.runner();
  for (const auto& p : source.problems()) notes.push_back(p);
  for (const auto& n : pipeline.perception().notes()) notes.push_back(n);

  const auto& counts = runner.counts();
  if (counts.predictions == 0) notes.push_back("the log has no odometry: the pose never moved");
  if (counts.observation_sets == 0 && counts.scans == 0) notes.push_back("the log has no landmark sightings or scans");
  if (counts.scans > 0 && counts.corners == 0) notes.push_back("no corners were found in any scan");
  if (runner.truth().empty()) notes.push_back("the log has no truth: accuracy metrics are null");

  const core::TrajectoryMetrics metrics = core::evaluateTrajectory(runner.trajectory(), runner.truth());
  core::Snapshot snapshot;
  runner.filter().fillSnapshot(snapshot);

  if (const auto path = command_line.value("--trajectory")) writeTrajectory(*path, runner.trajectory());
  if (const auto path = command_line.value("--map")) writeMap(*path, snapshot);

  nlohmann::json result;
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
  if (counts.headings > 0) result["compass"] = {{"readings", counts.headings}, {"refused", counts.headings_refused}};
  if (counts.scans_matched + counts.scan_matches_refused > 0) {
    result["scan_matching"] = {{"matched", counts.scans_matched},
                               {"refused", counts.scan_matches_refused},
                               {"runtime_s", runner.scanMatchingSeconds()}};
  }
  if (const auto* fast_slam = dynamic_cast<const core::FastSlam*>(&runner.filter());
      fast_slam != nullptr && run_options.fastslam.velocity_lag_sigma_s > 0.0) {
    result["velocity_lag_s"] = fast_slam->meanVelocityLag();
  }
  if (source.isMissionLog()) {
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
  result["notes"] = notes;
  out << result.dump() << "\n";
  for (const auto& n : notes) err << "tankside-cli slam: " << n.get<std::string>() << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
