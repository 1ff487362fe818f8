// The review's file outputs: plot CSV, trajectory and map CSV, SVG plots and maps.
#include <cmath>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "tankside/core/review/plot_csv.h"
#include "tankside/core/review/svg_map.h"
#include "tankside/core/review/svg_plot.h"
#include "tankside/core/review/svg_text.h"
#include "tankside/core/review/trajectory_csv.h"

namespace tankside::core {
namespace {

Plot twoSeries() {
  Plot plot{"position_error", "Position error", "error (m)", {}, {}};
  plot.series.push_back({"ekf", {1.0, 2.0, 3.0}, {0.1, 0.2, 0.125}, false});
  plot.series.push_back({"ekf 2-sigma", {1.0, 3.0}, {0.5, 0.6}, true});
  return plot;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The "x,y x,y ..." list of the element that carries `attribute`.
std::vector<std::pair<double, double>> pointsOf(const std::string& svg, const std::string& attribute) {
  const auto at = svg.find(attribute);
  if (at == std::string::npos) return {};
  const auto start = svg.find("points=\"", at) + 8;
  const std::string list = svg.substr(start, svg.find('"', start) - start);
  std::vector<std::pair<double, double>> points;
  std::istringstream in(list);
  for (std::string pair; in >> pair;) {
    const auto comma = pair.find(',');
    points.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
  }
  return points;
}

TEST(PlotCsv, LongFormOnlyTheVisibleRange) {
  std::ostringstream out;
  writePlotCsv(out, {twoSeries()}, 1.5, 3.0);
  EXPECT_EQ(lines(out.str()), (std::vector<std::string>{"plot,series,t_s,value", "position_error,ekf,2,0.20000000000000001",
                                                        "position_error,ekf,3,0.125",
                                                        "position_error,ekf 2-sigma,3,0.59999999999999998"}));
  EXPECT_THROW(writePlotCsvFile("/nonexistent-dir/x.csv", {twoSeries()}, 0, 1), std::runtime_error);
}

TEST(TrajectoryCsv, HeadersAndRowsOfFormatsMd) {
  std::vector<TrajectoryRow> rows(2);
  rows[0].t_s = 0.5;
  rows[0].world_from_body = Pose2(1.25, -0.5, 0.1);
  rows[1].t_s = 1.0;
  rows[1].world_from_body = Pose2(1.5, -0.25, -3.0);
  std::ostringstream trajectory;
  writeTrajectoryCsv(trajectory, rows);
  EXPECT_EQ(lines(trajectory.str()), (std::vector<std::string>{"t,x,y,theta", "0.5,1.25,-0.5,0.1", "1,1.5,-0.25,-3"}));

  LandmarkEstimate l;
  l.id = 7;
  l.position_m = {2.0, 3.5};
  l.covariance_m2 << 0.01, 0.002, 0.002, 0.04;
  std::ostringstream map;
  writeMapCsv(map, {l});
  EXPECT_EQ(lines(map.str()), (std::vector<std::string>{"id,x,y,sxx,sxy,syy", "7,2,3.5,0.01,0.002,0.04"}));
}

TEST(SvgPlot, OnePolylinePerSeriesInsideTheChart) {
  const std::string svg = svgPlot(twoSeries(), {720, 260});
  EXPECT_NE(svg.find("data-plot=\"position_error\""), std::string::npos);
  const auto ekf = pointsOf(svg, "data-series=\"ekf\"");
  ASSERT_EQ(ekf.size(), 3u);
  const auto bound = pointsOf(svg, "data-series=\"ekf 2-sigma\"");
  ASSERT_EQ(bound.size(), 2u);
  // Time runs left to right; a larger value is higher up (smaller y).
  EXPECT_LT(ekf[0].first, ekf[1].first);
  EXPECT_GT(ekf[0].second, ekf[1].second);
  EXPECT_DOUBLE_EQ(ekf[0].first, bound[0].first);  // the same time, the same column
  EXPECT_LT(bound[1].second, ekf[2].second);       // the bound above the error
  for (const auto& [x, y] : ekf) {
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 720.0);
    EXPECT_GE(y, 0.0);
    EXPECT_LE(y, 260.0);
  }
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);  // the bound is dashed

  Plot empty{"nees", "NEES", "NEES", {}, "the log has no ground truth <here>"};
  const std::string none = svgPlot(empty);
  EXPECT_NE(none.find("the log has no ground truth &lt;here&gt;"), std::string::npos);
  EXPECT_EQ(none.find("<polyline"), std::string::npos);
}

TEST(SvgMap, TracksInWorldMetresAndLandmarkEllipses) {
  MapDrawing map;
  map.outline_m = {{{0, 0}, {3.5, 0}, {3.5, 3}, {0, 3}}};
  map.tracks.push_back({"ekf", "#c000c0", {{0.5, 0.5}, {1.2345678, 0.75}, {2.0, -0.125}}});
  LandmarkEstimate l;
  l.id = 3;
  l.position_m = {3.5, 3.0};
  l.covariance_m2 << 0.04, 0.0, 0.0, 0.01;
  l.permanent = true;
  map.landmarks = {l};
  const std::string svg = svgMap(map);
  const auto points = pointsOf(svg, "data-track=\"ekf\"");
  ASSERT_EQ(points.size(), 3u);
  EXPECT_DOUBLE_EQ(points[1].first, 1.234568);  // 7 significant digits
  EXPECT_DOUBLE_EQ(points[2].second, -0.125);
  EXPECT_NE(svg.find("scale(1,-1)"), std::string::npos);  // y up
  // 2-sigma semi-axes: 2 * 0.2 along x, 2 * 0.1 along y.
  EXPECT_NE(svg.find("data-id=\"3\""), std::string::npos);
  EXPECT_NE(svg.find("rx=\"0.4\" ry=\"0.2\""), std::string::npos) << svg;
}

TEST(SvgText, EscapesNumbersAndSteps) {
  EXPECT_EQ(escapeMarkup("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
  EXPECT_EQ(svgNumber(std::nan("")), "0");
  EXPECT_EQ(svgNumber(0.5), "0.5");
  EXPECT_DOUBLE_EQ(niceStep(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(niceStep(0.7, 8), 0.1);
  EXPECT_DOUBLE_EQ(niceStep(130.0, 5), 20.0);
}

}  // namespace
}  // namespace tankside::core
