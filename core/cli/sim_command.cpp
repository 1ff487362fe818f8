#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <ostream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "command_line.h"
#include "number_arguments.h"
#include "tankside/core/model/output_file.h"
#include "input_files.h"
#include "parameter_arguments.h"
#include "sim_metadata.h"
#include "subcommands.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/sim/simulated_trial.h"

namespace tankside::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: tankside-cli sim --scenario NAME|FILE.yaml [--duration S] [--seed N]\n"
    "                        [--out MISSION.mcap] [--frames DIR] [--frame-stride K]\n"
    "                        [--params P.yaml]... [--set key=value]...\n\n"
    "Runs a simulated tank trial: the vehicle drives the scenario's route while its forward\n"
    "laser camera, downward camera and compass produce the same events a real vehicle does.\n"
    "NAME is a bundled scenario (paper-room, l-tank, pool, cistern) or any scenario file.\n"
    "Every simulator setting is a sim.* parameter (tankside-cli params lists them);\n"
    "--seed and --duration set sim.seed and sim.duration_s. The same seed gives the same\n"
    "frames and events, bit for bit.\n\n"
    "--frames DIR writes every K-th forward and downward frame as PNG, each with a JSON file\n"
    "of its ground truth beside it (pose; true depth per undistorted column; true floor shift).\n"
    "--out MISSION.mcap records every event as a mission log (truth on its own topics, which\n"
    "no estimator reads), with both cameras' calibrations, the scenario and the parameter set\n"
    "as metadata. The same seed gives the same log.\n\n"
    "Prints one JSON object: {\"scenario\",\"seed\",\"duration_s\",\"events\":{kind: count},\n"
    "\"distance_m\",\"route_finished\",\"final_pose\",\"frames_written\",\"events_recorded\",\n"
    "\"log_files\",\"elapsed_s\",\"real_time_factor\"}.\n";

nlohmann::json poseJson(const core::Pose2& pose) {
  return {{"x_m", pose.x()}, {"y_m", pose.y()}, {"theta_rad", pose.theta()}};
}

std::string frameName(const char* kind, std::uint64_t sequence) {
  char name[64];
  std::snprintf(name, sizeof(name), "%s_%06llu", kind, static_cast<unsigned long long>(sequence));
  return name;
}

// Each frame file goes through a temporary renamed into place: never half a file.
void writeJson(const fs::path& path, const nlohmann::json& json) {
  core::writeOutputFile(path, json.dump(1) + "\n", {}, "frame truth");
}

void writePng(const fs::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", image, png)) throw std::runtime_error("cannot encode " + path.string());
  core::writeOutputFile(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
                        {}, "frame");
}

void dumpForward(const fs::path& dir, const core::ForwardFrame& frame,
                 const core::ForwardFrameTruth& truth, const core::SimOptions& options) {
  const std::string name = frameName("forward", frame.header.sequence);
  writePng(dir / (name + ".png"), frame.image_bgr);
  nlohmann::json depths = nlohmann::json::array();
  for (double z : truth.depth_m) depths.push_back(std::isnan(z) ? nlohmann::json(nullptr) : nlohmann::json(z));
  const auto& k = options.forward.intrinsics;
  const auto& d = options.forward.distortion;
  writeJson(dir / (name + ".json"),
            {{"capture_s", truth.capture.seconds()},
             {"sequence", truth.sequence},
             {"world_from_body", poseJson(truth.world_from_body)},
             {"camera", {{"width_px", k.width_px}, {"height_px", k.height_px}, {"fx_px", k.fx_px},
                         {"fy_px", k.fy_px}, {"cx_px", k.cx_px}, {"cy_px", k.cy_px},
                         {"distortion_model", "plumb_bob"},
                         {"distortion_coefficients", {d.k1, d.k2, d.p1, d.p2, d.k3}}}},
             {"laser_baseline_m", options.forward.laser.baseline_m},
             {"depth_m_per_undistorted_column", depths}});
}

void dumpDownward(const fs::path& dir, const core::DownwardFrame& frame,
                  const core::DownwardFrameTruth& truth) {
  const std::string name = frameName("downward", frame.header.sequence);
  writePng(dir / (name + ".png"), frame.image);
  nlohmann::json json = {{"capture_s", truth.capture.seconds()},
                         {"sequence", truth.sequence},
                         {"world_from_body", poseJson(truth.world_from_body)},
                         {"m_per_px", truth.m_per_px}};
  if (truth.has_previous) {
    json["shift_from_previous"] = {{"du_px", truth.shift.du_px}, {"dv_px", truth.shift.dv_px},
                                   {"dtheta_rad", truth.shift.dtheta_rad}};
  } else {
    json["shift_from_previous"] = nullptr;
  }
  writeJson(dir / (name + ".json"), json);
}

}  // namespace

int runSimCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = parameterOptions();
  options.push_back({"--scenario", true, false});
  options.push_back({"--duration", true, false});
  options.push_back({"--seed", true, false});
  options.push_back({"--frames", true, false});
  options.push_back({"--out", true, false});
  options.push_back({"--frame-stride", true, false});
  CommandLine command_line("sim", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(0, 0, "no positional arguments");
  const auto scenario_name = command_line.value("--scenario");
  if (!scenario_name) throw UsageError("sim: --scenario NAME|FILE.yaml is required");
  const long stride = wholeNumberOption(command_line, "sim", "--frame-stride", 1, 1, 1'000'000);

  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  core::SimOptions sim_options;
  core::Scenario scenario;
  try {
    applyParameterArguments(command_line, registry);
    if (const auto seed = command_line.value("--seed")) registry.setFromText("sim.seed", *seed);
    if (const auto duration = command_line.value("--duration")) registry.setFromText("sim.duration_s", *duration);
    sim_options = core::simOptionsFrom(registry);
    scenario = core::loadScenarioFile(core::resolveScenario(*scenario_name, core::bundledScenarioDirectories()));
  } catch (const std::exception& e) {
    err << "tankside-cli sim: " << e.what() << "\n";
    return kExitBadInput;
  }

  std::optional<fs::path> frames_dir;
  if (const auto dir = command_line.value("--frames")) {
    frames_dir = *dir;
    std::error_code ec;
    fs::create_directories(*frames_dir, ec);
    if (ec) {
      err << "tankside-cli sim: cannot create " << *dir << ": " << ec.message() << "\n";
      return kExitBadInput;
    }
  }

  const auto started = std::chrono::steady_clock::now();
  core::SimulatedTrial trial(scenario, sim_options);
  std::unique_ptr<core::log::MissionRecorder> recorder;
  if (const auto path = command_line.value("--out")) {
    try {
      core::refuseOverwritingInputs(*path, inputFiles(command_line), "mission log");
      recorder = std::make_unique<core::log::MissionRecorder>(*path, missionMetadata(scenario, sim_options, registry));
    } catch (const std::exception& e) {
      err << "tankside-cli sim: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  std::int64_t recorded = 0;
  std::map<std::string, std::int64_t> counts;
  std::int64_t frames_written = 0;
  core::Pose2 final_pose = scenario.start;
  while (auto event = trial.next()) {
    ++counts[core::eventKindName(event->event)];
    if (const auto* truth = std::get_if<core::GroundTruthPose>(&event->event)) final_pose = truth->world_from_body;
    if (recorder) {
      const core::log::RecordResult result = recorder->record(event->event);
      if (!result.written) {
        err << "tankside-cli sim: recording stopped: " << result.why << "\n";
        recorder->close();
        return kExitBadInput;
      }
      ++recorded;
    }
    if (!frames_dir) continue;
    if (const auto* frame = std::get_if<core::ForwardFrame>(&event->event)) {
      if (frame->header.sequence % static_cast<std::uint64_t>(stride) != 0) continue;
      dumpForward(*frames_dir, *frame, *event->forward_truth, sim_options);
      ++frames_written;
    } else if (const auto* down = std::get_if<core::DownwardFrame>(&event->event)) {
      if (down->header.sequence % static_cast<std::uint64_t>(stride) != 0) continue;
      dumpDownward(*frames_dir, *down, *event->downward_truth);
      ++frames_written;
    }
  }
  std::vector<std::string> log_files;
  if (recorder) {
    recorder->close();
    log_files = recorder->files();
  }
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  // Dividing (rather than multiplying by 1e-9) prints whole seconds exactly.
  const double duration_s = static_cast<double>(trial.end().nanoseconds()) / 1e9;
  nlohmann::json summary = {{"scenario", scenario.name},
                            {"seed", sim_options.seed},
                            {"duration_s", duration_s},
                            {"events", counts},
                            {"distance_m", trial.distanceTravelledM()},
                            {"route_finished", trial.routeFinished()},
                            {"final_pose", poseJson(final_pose)},
                            {"frames_written", frames_written},
                            {"events_recorded", recorded},
                            {"log_files", log_files},
                            {"elapsed_s", elapsed_s},
                            {"real_time_factor", elapsed_s > 0.0 ? duration_s / elapsed_s : 0.0}};
  out << summary.dump() << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
