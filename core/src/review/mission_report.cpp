#include "tankside/core/review/mission_report.h"

#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "tankside/core/model/output_file.h"
#include "tankside/core/review/svg_plot.h"
#include "tankside/core/review/svg_text.h"

namespace tankside::core {

namespace {

constexpr const char* kStyle =
    "body{font-family:sans-serif;margin:24px;color:#222;max-width:1000px}"
    "h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}"
    "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}"
    "td.num{text-align:right;font-variant-numeric:tabular-nums}.legend span{margin-right:16px}"
    ".note{color:#8a5a00}.plot{display:block;margin:8px 0}";

// The shortest text that reads back to the same double, as the command line's JSON writes it.
std::string exactNumber(double value) { return nlohmann::json(value).dump(); }

std::string shortNumber(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

void metricCell(std::ostringstream& html, const std::string& filter, const char* metric,
                const std::optional<double>& value) {
  html << "<td class=\"num\" data-filter=\"" << escapeMarkup(filter) << "\" data-metric=\"" << metric
       << "\" data-value=\"" << (value ? exactNumber(*value) : "null") << "\">"
       << (value ? shortNumber(*value) : "n/a") << "</td>";
}

}  // namespace


std::string renderMissionReportHtml(const MissionReport& report) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escapeMarkup(report.title)
       << "</title><style>" << kStyle << "</style></head><body>\n";
  html << "<h1>" << escapeMarkup(report.title) << "</h1>\n<p>Source: <code>" << escapeMarkup(report.source)
       << "</code>. Written by " << escapeMarkup(report.generator) << ".</p>\n";
  for (const std::string& note : report.notes) html << "<p class=\"note\">" << escapeMarkup(note) << "</p>\n";

  html << "<h2>Metrics</h2>\n<table id=\"metrics\"><tr><th>filter</th><th>steps</th><th>landmarks</th>"
          "<th>ATE RMSE (m)</th><th>RMSE unaligned (m)</th><th>max error (m)</th><th>final error (m)</th>"
          "<th>mean NEES</th><th>filter time (s)</th></tr>\n";
  for (const ReportFilterRow& row : report.filters) {
    html << "<tr><td>" << escapeMarkup(row.filter) << "</td><td class=\"num\" data-filter=\""
         << escapeMarkup(row.filter) << "\" data-metric=\"steps\" data-value=\"" << row.steps << "\">" << row.steps
         << "</td><td class=\"num\" data-filter=\"" << escapeMarkup(row.filter)
         << "\" data-metric=\"landmarks\" data-value=\"" << row.landmarks << "\">" << row.landmarks << "</td>";
    metricCell(html, row.filter, "ate_rmse_m", row.metrics.ate_rmse_m);
    metricCell(html, row.filter, "rmse_unaligned_m", row.metrics.rmse_unaligned_m);
    metricCell(html, row.filter, "max_error_m", row.metrics.max_error_m);
    metricCell(html, row.filter, "final_error_m", row.metrics.final_error_m);
    metricCell(html, row.filter, "nees_mean", row.metrics.nees_mean);
    html << "<td class=\"num\">" << shortNumber(row.runtime_s) << "</td></tr>\n";
  }
  html << "</table>\n";

  html << "<h2>Map</h2>\n" << svgMap(report.map) << "<p class=\"legend\">";
  for (const MapTrack& track : report.map.tracks) {
    html << "<span style=\"color:" << escapeMarkup(track.colour) << "\">&#9644; " << escapeMarkup(track.label)
         << " (" << track.points_m.size() << " poses)</span>";
  }
  if (!report.map.landmarks.empty()) html << "<span style=\"color:#b000b0\">&#9679; landmarks, 2-sigma</span>";
  if (!report.map.true_landmarks_m.empty()) html << "<span>&#9633; true landmarks</span>";
  html << "</p>\n";

  html << "<h2>Plots</h2>\n";
  for (const Plot& plot : report.plots) {
    SvgPlotOptions options;
    if (plot.key == "laser_range") options.height_px = 360;
    html << svgPlot(plot, options);
    if (!plot.empty_reason.empty()) html << "<p class=\"note\">" << escapeMarkup(plot.empty_reason) << "</p>\n";
  }

  html << "<h2>Log statistics</h2>\n<table id=\"statistics\">\n";
  for (const auto& [what, value] : report.statistics) {
    html << "<tr><td>" << escapeMarkup(what) << "</td><td class=\"num\">" << escapeMarkup(value) << "</td></tr>\n";
  }
  html << "</table>\n";

  html << "<h2>Bookmarks</h2>\n";
  if (report.bookmarks.empty()) {
    html << "<p>No bookmarks.</p>\n";
  } else {
    html << "<table id=\"bookmarks\"><tr><th>t (s)</th><th>label</th><th>note</th></tr>\n";
    for (const Bookmark& b : report.bookmarks) {
      html << "<tr><td class=\"num\">" << shortNumber(b.t_s) << "</td><td>" << escapeMarkup(b.label) << "</td><td>"
           << escapeMarkup(b.note) << "</td></tr>\n";
    }
    html << "</table>\n";
  }

  html << "<h2>Parameters in force</h2>\n<table id=\"parameters\">\n";
  for (const auto& [name, value] : report.parameters) {
    html << "<tr><td><code>" << escapeMarkup(name) << "</code></td><td>" << escapeMarkup(value) << "</td></tr>\n";
  }
  html << "</table>\n</body></html>\n";
  return html.str();
}

void writeMissionReport(const std::string& path, const MissionReport& report,
                        const std::vector<std::filesystem::path>& inputs) {
  writeOutputFile(path, renderMissionReportHtml(report), inputs, "report");
}

}  // namespace tankside::core

namespace tankside::core {

MapDrawing mapDrawingFrom(const ReviewData& data, std::vector<LandmarkEstimate> landmarks,
                          std::vector<Eigen::Vector2d> true_landmarks_m,
                          std::vector<std::vector<Eigen::Vector2d>> outline_m) {
  MapDrawing map;
  map.outline_m = std::move(outline_m);
  if (!data.truth.empty()) {
    MapTrack truth{"truth", trackColour("truth"), {}};
    for (const TruthSample& s : data.truth) truth.points_m.push_back(s.world_from_body.translation());
    map.tracks.push_back(std::move(truth));
  }
  for (const FilterTrack& track : data.tracks) {
    MapTrack drawn{track.filter, trackColour(track.filter), {}};
    for (const TrajectoryRow& row : track.rows) drawn.points_m.push_back(row.world_from_body.translation());
    map.tracks.push_back(std::move(drawn));
  }
  map.landmarks = std::move(landmarks);
  map.true_landmarks_m = std::move(true_landmarks_m);
  return map;
}

}  // namespace tankside::core
