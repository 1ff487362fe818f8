#pragma once
// The mission report: one self-contained HTML file (no scripts, no external files; map and
// plots as inline SVG) that the station and `tankside-cli report` write alike.
//
// Machine-readable where it matters: each metric cell carries data-filter, data-metric and
// data-value (the shortest text that reads back to the same double, as the command line's
// JSON has it, or "null"), each plot is an
// <svg data-plot="KEY">, each map track a <polyline data-track="LABEL">.

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tankside/core/eval/trajectory_metrics.h"
#include "tankside/core/review/bookmark_file.h"
#include "tankside/core/review/review_series.h"
#include "tankside/core/review/svg_map.h"
#include "tankside/core/review/svg_text.h"

namespace tankside::core {

struct ReportFilterRow {
  std::string filter;
  std::size_t steps = 0;
  std::size_t landmarks = 0;
  double runtime_s = 0.0;
  TrajectoryMetrics metrics;
};

struct MissionReport {
  std::string title;   // "Mission report: trial.mcap"
  std::string source;  // the log's path or the live source's name
  std::string generator;  // "tankside-cli 0.1.0", "tankside 0.1.0"
  std::vector<ReportFilterRow> filters;
  MapDrawing map;
  std::vector<Plot> plots;
  std::vector<std::pair<std::string, std::string>> parameters;  // name, value
  std::vector<std::pair<std::string, std::string>> statistics;  // what, how many / how long
  std::vector<Bookmark> bookmarks;
  std::vector<std::string> notes;  // what the reader should know (no truth, problems read)
};

std::string renderMissionReportHtml(const MissionReport& report);

// Writes the report through a temporary renamed into place (model/output_file.h), never over
// one of `inputs`; throws std::runtime_error naming the path when it cannot be written.
void writeMissionReport(const std::string& path, const MissionReport& report,
                        const std::vector<std::filesystem::path>& inputs = {});

}  // namespace tankside::core

namespace tankside::core {

// The report's map from a run's data: the truth and each filter's track in trackColour(),
// the given landmarks (the estimate) and true landmarks.
MapDrawing mapDrawingFrom(const ReviewData& data, std::vector<LandmarkEstimate> landmarks,
                          std::vector<Eigen::Vector2d> true_landmarks_m,
                          std::vector<std::vector<Eigen::Vector2d>> outline_m = {});

}  // namespace tankside::core
