#include <chrono>
#include <filesystem>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "command_line.h"
#include "input_files.h"
#include "log_problems.h"
#include "tankside/core/model/output_file.h"
#include "parameter_arguments.h"
#include "subcommands.h"
#include "tankside/core/eval/trajectory_metrics.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_reader.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/slam/slam_parameters.h"
#include "tankside/core/slam/slam_runner.h"
#include "tankside/core/vo/visual_odometry_stage.h"
#include "tankside/core/vo/vo_parameters.h"
#include "trajectory_output.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli deadreckon MISSION.mcap [--trajectory OUT.csv] [--params P.yaml]...\n"
    "                                [--set key=value]... [--init-from-truth]\n\n"
    "Dead reckoning as the seed paper does it (section 4): visual odometry from the downward\n"
    "camera's frames, rotated into the world by the compass heading (eqs. 15-17). Only the\n"
    "log's downward images, compass headings and ground truth are read; vo.* parameters set\n"
    "the visual odometry (vo.method=paper for the paper's own method).\n"
    "Prints one JSON object with the metrics of `tankside-cli slam` (null without truth):\n"
    "{\"filter\":\"deadreckon\",\"steps\",\"runtime_s\",\"ate_rmse_m\",\"rmse_unaligned_m\",\n"
    " \"max_error_m\",\"final_error_m\",\"nees_mean\",\"distance_m\",\"final_error_fraction\",\n"
    " \"vo\":{\"method\",\"frames\",\"increments\",\"rejected\",\"references_dropped\",\n"
    "       \"reasons\":{..},\"mean_ms\"}, \"notes\":[..]}\n"
    "distance_m is the true path length; final_error_fraction is final_error_m / distance_m.\n"
    "--trajectory writes t,x,y,theta per step; --init-from-truth starts at the first truth pose.\n";

double pathLength(const std::vector<core::TruthSample>& truth) {
  double length = 0.0;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    length += (truth[k].world_from_body.translation() - truth[k - 1].world_from_body.translation())
                  .norm();
  }
  return length;
}

// The reason's kind: the text before its first ':' ("weak match", "ambiguous match", ...).
std::string reasonKind(const std::string& reason) { return reason.substr(0, reason.find(':')); }

}  // namespace

int runDeadreckonCommand(const std::vector<std::string>& args, std::ostream& out,
                         std::ostream& err) {
  std::vector<OptionSpec> options = parameterOptions();
  options.push_back({"--trajectory", true, false});
  options.push_back({"--init-from-truth", false, false});
  CommandLine command_line("deadreckon", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(1, 1, "one mission log");
  const std::string& path = command_line.positionals()[0];

  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  applyParameterArguments(command_line, registry);
  registry.setFromText("slam.filter", "deadreckon");
  registry.setFromText("slam.compass_use", "control");
  const core::SlamRunOptions run_options = core::slamRunOptionsFrom(registry);
  const core::VoOptions vo_options = core::voOptionsFrom(registry);

  const std::vector<std::filesystem::path> inputs = inputFiles(command_line);
  if (const auto csv = command_line.value("--trajectory")) {
    core::refuseOverwritingInputs(*csv, inputs, "trajectory");
  }
  std::unique_ptr<core::log::McapReader> reader;
  try {
    reader = openMissionLog(path);
  } catch (const std::exception& e) {
    err << "tankside-cli deadreckon: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (reader->channelByTopic(core::log::kDownwardImageTopic) == nullptr) {
    err << "tankside-cli deadreckon: " << path << ": the log has no "
        << core::log::kDownwardImageTopic << " channel\n";
    return kExitBadInput;
  }
  core::log::McapReadOptions read_options;
  read_options.topics = {core::log::kDownwardImageTopic, core::log::kHeadingTopic,
                         core::log::kTruthPoseTopic};

  nlohmann::json notes = nlohmann::json::array();
  std::optional<core::SlamRunner> runner;
  if (!command_line.has("--init-from-truth")) runner.emplace(run_options, core::Pose2(), false);
  core::VisualOdometryStage stage(vo_options);
  std::map<std::string, std::uint64_t> reasons;
  std::uint64_t bad_frames = 0;
  double vo_ms = 0.0;
  std::vector<core::SensorEvent> waiting;  // before the first truth pose, with --init-from-truth
  const auto wall_start = std::chrono::steady_clock::now();

  const auto feed = [&](const core::SensorEvent& event) {
    const auto* frame = std::get_if<core::DownwardFrame>(&event);
    if (frame == nullptr) {
      runner->process(event);
      return;
    }
    std::optional<core::TranslationOdometry> odometry;
    try {
      odometry = stage.process(*frame);
    } catch (const std::invalid_argument& e) {
      if (bad_frames++ == 0) notes.push_back(std::string("downward frame skipped: ") + e.what());
      return;
    }
    vo_ms += stage.lastResult().elapsed_ms;
    if (odometry) runner->process(core::SensorEvent(*odometry));
    const core::VoFrameResult& result = stage.lastResult();
    if (result.has_reference && !result.shift.valid) ++reasons[reasonKind(result.shift.reason)];
  };
  const core::log::MissionReadReport report =
      core::log::readSensorEvents(*reader, read_options, [&](core::SensorEvent&& event) {
        if (!runner) {
          if (const auto* truth = std::get_if<core::GroundTruthPose>(&event)) {
            runner.emplace(run_options, truth->world_from_body, false);
            for (const auto& e : waiting) feed(e);
            waiting.clear();
          } else if (!std::holds_alternative<core::DownwardFrame>(event)) {
            waiting.push_back(std::move(event));
            return true;
          } else {
            return true;  // frames before the start pose is known cannot be integrated
          }
        }
        feed(event);
        return true;
      });
  if (!runner) {
    notes.push_back("--init-from-truth: the log has no truth; started at the origin");
    runner.emplace(run_options, core::Pose2(), false);
    for (const auto& e : waiting) feed(e);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const std::vector<core::log::McapProblem> problems = allProblems(*reader, report.problems);
  if (!problems.empty()) {
    notes.push_back(std::to_string(problems.size()) +
                    " problems in the log, listed in \"problems\"; what they touched was skipped");
  }

  const core::VoCounts& counts = stage.counts();
  if (counts.frames == 0) notes.push_back("the log has no downward frames: the pose never moved");
  if (runner->counts().headings == 0)
    notes.push_back("the log has no compass headings: the heading stayed at the start");
  if (bad_frames > 1)
    notes.push_back(std::to_string(bad_frames) + " downward frames could not be used");
  if (runner->truth().empty()) notes.push_back("the log has no truth: accuracy metrics are null");

  const core::TrajectoryMetrics metrics =
      core::evaluateTrajectory(runner->trajectory(), runner->truth());
  if (const auto csv = command_line.value("--trajectory"))
    writeTrajectory(*csv, runner->trajectory(), inputs);

  nlohmann::json result;
  result["filter"] = run_options.filter;
  result["steps"] = runner->trajectory().size();
  result["landmarks"] = 0;
  result["runtime_s"] = runner->filterSeconds();
  addTrajectoryMetrics(metrics, result);
  const double distance_m = pathLength(runner->truth());
  result["distance_m"] =
      runner->truth().empty() ? nlohmann::json(nullptr) : nlohmann::json(distance_m);
  result["final_error_fraction"] = metrics.final_error_m && distance_m > 0.0
                                       ? nlohmann::json(*metrics.final_error_m / distance_m)
                                       : nlohmann::json(nullptr);
  result["wall_time_s"] = wall_s;
  result["vo"] = {
      {"method", core::voMethodName(vo_options.method)},
      {"frames", counts.frames},
      {"increments", counts.increments},
      {"rejected", counts.rejected},
      {"references_dropped", counts.references_dropped},
      {"reasons", reasons},
      {"mean_ms", counts.frames > 0 ? vo_ms / static_cast<double>(counts.frames) : 0.0}};
  result["problems"] = problemList(problems);
  result["skipped"] = {{"readings", runner->counts().readings_skipped},
                       {"reasons", runner->skipReasons()}};
  result["notes"] = notes;
  out << result.dump() << "\n";
  for (const auto& n : notes) err << "tankside-cli deadreckon: " << n.get<std::string>() << "\n";
  printProblems("deadreckon", path, problems, err);
  if (report.events == 0 && !problems.empty()) {
    err << "tankside-cli deadreckon: " << path << ": no event of the log could be read\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace tankside::cli
