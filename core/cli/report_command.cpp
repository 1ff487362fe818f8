#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "input_files.h"
#include "log_problems.h"
#include "subcommands.h"
#include "tankside/core/model/input_file.h"
#include "tankside/core/model/output_file.h"
#include "tankside/core/params/parameter_spec.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/pipeline/mission_log_source.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/pipeline/sensor_pipeline.h"
#include "tankside/core/review/bookmark_file.h"
#include "tankside/core/review/log_bookmarks.h"
#include "tankside/core/review/mission_report.h"
#include "tankside/core/review/review_run.h"
#include "tankside/core/version.h"
#include "slam_run.h"
#include "trajectory_output.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli report INPUT --out REPORT.html [--filter ekf|fastslam|deadreckon]...\n"
    "                    [--params P.yaml]... [--set key=value]... [--known-ids]\n"
    "                    [--init-from-truth] [--seed N]\n\n"
    "Runs the pipeline over INPUT (a .mcap mission log or a .rblog text log) as `slam` does,\n"
    "into each filter given (default: ekf, fastslam and deadreckon, from one perception pass),\n"
    "and writes one self-contained HTML file: the map with every track and the landmarks, the\n"
    "position and heading errors against truth with each filter's 2-sigma bound, the NEES with\n"
    "its chi-square interval, the laser range per segment, the visual odometry's score, the\n"
    "metrics table, the log statistics, the bookmarks (those the log records on\n"
    "/station/bookmark and those saved beside it in INPUT.bookmarks.json) and the parameter\n"
    "set in force. Each filter's metrics are those\n"
    "`slam --filter F` prints with the same options. Prints {\"out\",\"filters\":[{\"filter\",\n"
    "metrics...}],\"notes\"}.\n";

std::string countText(std::uint64_t n) { return std::to_string(n); }

}  // namespace

int runReportCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = logRunOptions();
  options.push_back({"--out", true, false});
  options.push_back({"--filter", true, true});
  CommandLine command_line("report", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(1, 1, "one INPUT file");
  const std::string input = command_line.positionals().front();
  const auto out_path = command_line.value("--out");
  if (!out_path) throw UsageError("report: --out REPORT.html is required");
  std::vector<std::string> filter_names = command_line.values("--filter");
  if (filter_names.empty()) filter_names = {"ekf", "fastslam", "deadreckon"};
  for (const auto& f : filter_names) {
    if (f != "ekf" && f != "fastslam" && f != "deadreckon") {
      throw UsageError("report: --filter '" + f + "' is not ekf, fastslam or deadreckon");
    }
  }
  checkSeedOption(command_line, "report");
  // The output is checked before the run: a clash with an input must not cost the whole run.
  const std::vector<std::filesystem::path> inputs = inputFiles(command_line);
  core::refuseOverwritingInputs(*out_path, inputs, "out");

  core::ParameterRegistry registry;
  applyLogRunArguments(command_line, registry);
  // Each filter exactly as `slam --filter F` would set it up.
  std::vector<core::SlamRunOptions> filters;
  for (const auto& f : filter_names) {
    registry.setFromText("slam.filter", f);
    filters.push_back(core::slamRunOptionsFrom(registry));
  }
  registry.setFromText("slam.filter", filter_names.front());

  // The one wiring `slam` and `eval` use: one perception pass feeding every filter.
  LogRunSetUp set_up = setUpLogRun(input, registry, command_line.has("--init-from-truth"));
  const std::unique_ptr<core::MissionLogSource>& source = set_up.source;
  const core::SourceDescription& description = set_up.description;
  std::vector<std::string> notes = std::move(set_up.notes);
  core::SensorPipelineOptions& pipeline_options = set_up.pipeline;
  pipeline_options.slam = filters.front();
  pipeline_options.more_filters.assign(filters.begin() + 1, filters.end());
  pipeline_options.known_ids = command_line.has("--known-ids");
  core::PipelineWorkerOptions headless;
  headless.publish = false;
  core::PipelineWorker worker(*source, pipeline_options, set_up.start, headless);
  core::ReviewRun run;
  std::uint64_t events = 0;
  worker.runToEnd([&](const core::SensorEvent& event, const core::SensorPipeline& pipeline) {
    ++events;
    run.observe(event, pipeline);
  });
  const core::SensorPipeline& pipeline = worker.pipeline();
  const std::vector<std::string> problems = source->status().problems;
  addRunNotes(problems, pipeline, notes);
  const core::ReviewData data = run.data(pipeline);
  if (data.truth.empty()) notes.push_back("the log has no truth: accuracy metrics are null and no error plots are drawn");

  core::MissionReport report;
  report.title = "Mission report: " + input;
  report.source = input;
  report.generator = std::string("tankside-cli ") + core::kVersion;
  report.notes = notes;
  nlohmann::json result;
  result["out"] = *out_path;
  result["filters"] = nlohmann::json::array();
  std::vector<core::LandmarkEstimate> landmarks;
  for (std::size_t i = 0; i < pipeline.filterCount(); ++i) {
    const core::SlamRunner& runner = pipeline.runner(i);
    core::Snapshot snapshot;
    runner.filter().fillSnapshot(snapshot);
    core::ReportFilterRow row;
    row.filter = filter_names[i];
    row.steps = runner.trajectory().size();
    row.landmarks = snapshot.landmarks.size();
    row.runtime_s = runner.filterSeconds();
    row.metrics = core::evaluateTrajectory(runner.trajectory(), runner.truth());
    // The map shows the first filter's landmarks (the one whose map the report is of).
    if (i == 0) landmarks = snapshot.landmarks;
    nlohmann::json filter_result;
    filter_result["filter"] = row.filter;
    filter_result["steps"] = row.steps;
    filter_result["landmarks"] = row.landmarks;
    addTrajectoryMetrics(row.metrics, filter_result);
    result["filters"].push_back(filter_result);
    report.filters.push_back(std::move(row));
  }
  std::vector<Eigen::Vector2d> true_landmarks;
  for (const auto& [id, position] : run.trueLandmarks()) true_landmarks.push_back(position);
  report.map = core::mapDrawingFrom(data, std::move(landmarks), std::move(true_landmarks), description.outline_m);
  report.plots = core::reviewPlots(data);
  for (const auto& [name, value] : registry.values()) {
    report.parameters.emplace_back(name, core::formatParameterValue(value));
  }

  if (run.firstStamp() && run.lastStamp()) {
    const double duration_s = static_cast<double>(*run.lastStamp() - *run.firstStamp()) * 1e-9;
    report.statistics.emplace_back("duration (s)", std::to_string(duration_s));
  }
  for (const auto& [kind, count] : run.eventCounts()) report.statistics.emplace_back(kind + " events", countText(count));
  const core::PerceptionCounts& p = pipeline.perception().counts();
  if (p.forward_frames > 0) {
    report.statistics.emplace_back("forward frames refused", countText(p.forward_frames_refused));
    report.statistics.emplace_back("valid laser segments per frame",
                                   std::to_string(static_cast<double>(p.valid_segments) /
                                                  static_cast<double>(p.forward_frames)));
  }
  if (p.downward_frames > 0) {
    const core::VoCounts& vo = pipeline.perception().visualOdometry().counts();
    report.statistics.emplace_back("downward frames refused", countText(p.downward_frames_refused));
    report.statistics.emplace_back("visual odometry increments", countText(vo.increments));
    report.statistics.emplace_back("visual odometry matches rejected", countText(vo.rejected));
  }
  report.statistics.emplace_back("problems while reading", countText(problems.size()));

  // The log's own bookmarks, then those saved beside it.
  const core::LogBookmarksResult recorded = core::readLogBookmarks(input);
  for (const auto& problem : recorded.problems) report.notes.push_back(problem);
  std::vector<core::Bookmark> bookmarks = recorded.bookmarks;
  const core::BookmarkReadResult sidecar = core::readBookmarks(core::bookmarkSidecarPath(input));
  if (!sidecar.error.empty()) report.notes.push_back("bookmarks not read: " + sidecar.error);
  for (const core::Bookmark& b : sidecar.bookmarks) core::insertBookmark(bookmarks, b);
  report.bookmarks = std::move(bookmarks);

  if (events == 0 && !problems.empty()) {
    printProblems("report", input, problems, err);
    err << "tankside-cli report: " << input << ": no event of the log could be read; no report written\n";
    return kExitBadInput;
  }
  core::writeMissionReport(*out_path, report, inputs);
  result["bookmarks"] = report.bookmarks.size();
  result["problems"] = problems;
  result["notes"] = report.notes;
  out << result.dump() << "\n";
  for (const auto& n : report.notes) err << "tankside-cli report: " << core::excerpt(n, 300) << "\n";
  printProblems("report", input, problems, err);
  return kExitOk;
}

}  // namespace tankside::cli
