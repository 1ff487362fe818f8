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
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/pipeline/mission_log_source.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/slam/slam_parameters.h"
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

// With --init-from-truth the dead reckoning starts at the first truth pose: downward frames
// before it cannot be integrated and are passed over; every other event goes through.
class FromFirstTruth : public core::EventSource {
 public:
  explicit FromFirstTruth(core::EventSource& source) : source_(source) {}
  core::SourceDescription describe() const override { return source_.describe(); }
  core::SourceStatus status() const override { return source_.status(); }
  void interrupt() override { source_.interrupt(); }
  core::SourceItem next(std::chrono::milliseconds timeout) override {
    while (true) {
      core::SourceItem item = source_.next(timeout);
      if (item.kind != core::SourceItem::Kind::kEvent) return item;
      if (std::holds_alternative<core::GroundTruthPose>(*item.event)) truth_seen_ = true;
      if (truth_seen_ || !std::holds_alternative<core::DownwardFrame>(*item.event)) return item;
    }
  }

 private:
  core::EventSource& source_;
  bool truth_seen_ = false;
};

constexpr const char* kRefusedPrefix = "downward frames refused by the visual odometry: ";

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
  core::MissionLogSourceOptions read_options;
  read_options.paced = false;
  read_options.topics = {core::log::kDownwardImageTopic, core::log::kHeadingTopic, core::log::kTruthPoseTopic};
  std::unique_ptr<core::MissionLogSource> source;
  try {
    source = core::MissionLogSource::open(path, read_options);
  } catch (const std::exception& e) {
    err << "tankside-cli deadreckon: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!source->isMissionLog()) {
    err << "tankside-cli deadreckon: " << path << ": not a mission log (.mcap)\n";
    return kExitBadInput;
  }
  if (source->reader()->channelByTopic(core::log::kDownwardImageTopic) == nullptr) {
    err << "tankside-cli deadreckon: " << path << ": the log has no "
        << core::log::kDownwardImageTopic << " channel\n";
    return kExitBadInput;
  }

  nlohmann::json notes = nlohmann::json::array();
  const bool from_truth = command_line.has("--init-from-truth");
  const std::optional<core::Pose2> first_truth = source->describe().initial_pose;
  core::SensorPipelineOptions pipeline_options = core::sensorPipelineOptionsFrom(registry);
  pipeline_options.slam = run_options;
  pipeline_options.perception.vo = vo_options;
  FromFirstTruth after_truth(*source);
  core::EventSource& events = from_truth ? static_cast<core::EventSource&>(after_truth) : *source;
  core::PipelineWorkerOptions headless;
  headless.publish = false;
  core::PipelineWorker worker(events, pipeline_options, from_truth && first_truth ? *first_truth : core::Pose2(),
                              headless);
  std::map<std::string, std::uint64_t> reasons;
  double vo_ms = 0.0;
  std::uint64_t refused_seen = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  std::uint64_t events_read = 0;
  worker.runToEnd([&](const core::SensorEvent& event, const core::SensorPipeline& pipeline) {
    ++events_read;
    if (!std::holds_alternative<core::DownwardFrame>(event)) return;
    const std::uint64_t refused = pipeline.perception().counts().downward_frames_refused;
    if (refused != refused_seen) {  // the frame was refused: no result of its own
      refused_seen = refused;
      return;
    }
    const core::VoFrameResult& result = pipeline.perception().visualOdometry().lastResult();
    vo_ms += result.elapsed_ms;
    if (result.has_reference && !result.shift.valid) ++reasons[reasonKind(result.shift.reason)];
  });
  if (from_truth && !first_truth) notes.push_back("--init-from-truth: the log has no truth; started at the origin");
  const core::SensorPipeline& pipeline = worker.pipeline();
  const core::SlamRunner* runner = &pipeline.runner();
  const std::uint64_t bad_frames = pipeline.perception().counts().downward_frames_refused;
  for (const std::string& n : pipeline.perception().notes()) {
    if (n.rfind(kRefusedPrefix, 0) == 0) {
      notes.insert(notes.begin(), std::string("downward frame skipped: ") + n.substr(std::string(kRefusedPrefix).size()));
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const std::vector<std::string> problems = source->status().problems;
  if (!problems.empty()) {
    notes.push_back(std::to_string(problems.size()) +
                    " problems in the log, listed in \"problems\"; what they touched was skipped");
  }

  const core::VoCounts& counts = pipeline.perception().visualOdometry().counts();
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
  result["problems"] = problems;
  result["skipped"] = {{"readings", runner->counts().readings_skipped},
                       {"reasons", runner->skipReasons()}};
  result["notes"] = notes;
  out << result.dump() << "\n";
  for (const auto& n : notes) err << "tankside-cli deadreckon: " << n.get<std::string>() << "\n";
  printProblems("deadreckon", path, problems, err);
  if (events_read == 0 && !problems.empty()) {
    err << "tankside-cli deadreckon: " << path << ": no event of the log could be read\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace tankside::cli
