// tankside-cli report: the HTML holds the metrics `slam` prints and the trajectory it writes.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../core/sim/sim_test_scenarios.h"
#include "cli_run.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/sim/simulated_trial.h"
#include "tankside/core/review/bookmark_file.h"

namespace tankside::cli {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// data-value of one metric cell, as a JSON value (a number or null).
nlohmann::json reportMetric(const std::string& html, const std::string& filter, const std::string& metric) {
  const std::string key = "data-filter=\"" + filter + "\" data-metric=\"" + metric + "\" data-value=\"";
  const auto at = html.find(key);
  if (at == std::string::npos) return "missing";
  const auto start = at + key.size();
  return nlohmann::json::parse(html.substr(start, html.find('"', start) - start));
}

std::vector<std::pair<double, double>> trackPoints(const std::string& html, const std::string& label) {
  const auto at = html.find("data-track=\"" + label + "\"");
  if (at == std::string::npos) return {};
  const auto start = html.find("points=\"", at) + 8;
  std::istringstream in(html.substr(start, html.find('"', start) - start));
  std::vector<std::pair<double, double>> points;
  for (std::string pair; in >> pair;) {
    const auto comma = pair.find(',');
    points.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
  }
  return points;
}

std::vector<std::pair<double, double>> csvPositions(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::pair<double, double>> points;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string t, x, y;
    std::getline(row, t, ',');
    std::getline(row, x, ',');
    std::getline(row, y, ',');
    points.emplace_back(std::stod(x), std::stod(y));
  }
  return points;
}

TEST(CliReport, HoldsTheMetricsAndTrajectoryOfSlamOnTheSameLog) {
  const fs::path dir = freshDirectory("report-mission");
  const std::string log = (dir / "trial.mcap").string();
  ASSERT_EQ(run({"sim", "--scenario", "paper-room", "--duration", "6", "--seed", "5", "--out", log}).code, 0);
  core::writeBookmarks(core::bookmarkSidecarPath(log), {{2.5, "first turn", "the left wall leaves the view"}});

  const fs::path html_path = dir / "report.html";
  const Result r = run({"report", log, "--out", html_path.string(), "--filter", "ekf", "--filter", "deadreckon",
                        "--init-from-truth"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary.at("bookmarks"), 1);
  const std::string html = slurp(html_path);

  for (const std::string filter : {"ekf", "deadreckon"}) {
    const fs::path trajectory = dir / (filter + ".csv");
    const Result slam = run({"slam", log, "--filter", filter, "--init-from-truth", "--trajectory", trajectory.string()});
    ASSERT_EQ(slam.code, 0) << slam.err;
    const auto json = nlohmann::json::parse(slam.out);
    for (const char* metric : {"steps", "landmarks", "ate_rmse_m", "rmse_unaligned_m", "max_error_m",
                               "final_error_m", "nees_mean"}) {
      EXPECT_EQ(reportMetric(html, filter, metric), json.at(metric)) << filter << " " << metric;
    }
    // The map's track is the trajectory `slam` writes, point for point.
    const auto drawn = trackPoints(html, filter);
    const auto written = csvPositions(trajectory);
    ASSERT_EQ(drawn.size(), written.size()) << filter;
    ASSERT_GT(drawn.size(), 100u);
    for (std::size_t i = 0; i < drawn.size(); i += 17) {
      EXPECT_NEAR(drawn[i].first, written[i].first, 1e-6 * std::max(1.0, std::abs(written[i].first))) << i;
      EXPECT_NEAR(drawn[i].second, written[i].second, 1e-6 * std::max(1.0, std::abs(written[i].second))) << i;
    }
  }
  EXPECT_FALSE(trackPoints(html, "truth").empty());
  // Error plots with data (the simulator gives truth), the laser and VO plots drawn.
  EXPECT_EQ(html.find("no ground truth"), std::string::npos);
  for (const char* series : {"data-series=\"ekf 2-sigma\"", "data-series=\"segment 11\"", "data-series=\"used\"",
                             "data-series=\"chi-square 95% upper\""}) {
    EXPECT_NE(html.find(series), std::string::npos) << series;
  }
  EXPECT_NE(html.find("first turn"), std::string::npos);
  EXPECT_NE(html.find("<code>laser.segments</code>"), std::string::npos);
  EXPECT_NE(html.find("forward_frame events"), std::string::npos);
}

TEST(CliReport, ATextLogWithoutFramesAndUsageErrors) {
  const fs::path dir = freshDirectory("report-rblog");
  const fs::path log = dir / "odometry.rblog";
  {
    std::ofstream out(log);
    out << "# rblog 1\n";
    for (int i = 0; i <= 20; ++i) {
      out << 0.1 * i << " odom_vw 0.5 0.0\n";
      out << 0.1 * i << " truth " << 0.05 * i << " 0 0\n";
    }
  }
  const fs::path html_path = dir / "report.html";
  const Result r = run({"report", log.string(), "--out", html_path.string(), "--filter", "ekf"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(html_path);
  EXPECT_NE(html.find("the log has no forward frames"), std::string::npos);
  EXPECT_NE(html.find("the log has no downward frames"), std::string::npos);
  EXPECT_TRUE(reportMetric(html, "ekf", "ate_rmse_m").is_number());

  EXPECT_EQ(run({"report", log.string()}).code, 2);                                   // no --out
  EXPECT_EQ(run({"report", log.string(), "--out", "x.html", "--filter", "kalman"}).code, 2);
  const Result missing = run({"report", (dir / "none.rblog").string(), "--out", html_path.string()});
  EXPECT_EQ(missing.code, 1);
  EXPECT_FALSE(missing.err.empty());
}

TEST(CliReport, ALogWithoutTruthHasNoErrorPlotsAndSaysWhy) {
  const fs::path dir = freshDirectory("report-no-truth");
  const fs::path log = dir / "odometry.rblog";
  {
    std::ofstream out(log);
    out << "# rblog 1\n";
    for (int i = 0; i <= 20; ++i) out << 0.1 * i << " odom_vw 0.5 0.0\n";
  }
  const fs::path html_path = dir / "report.html";
  const Result r = run({"report", log.string(), "--out", html_path.string(), "--filter", "ekf"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(html_path);
  EXPECT_TRUE(reportMetric(html, "ekf", "ate_rmse_m").is_null());
  EXPECT_NE(html.find("the log has no ground truth"), std::string::npos);
  EXPECT_EQ(html.find("data-series=\"ekf 2-sigma\""), std::string::npos);  // no error plot drawn
  EXPECT_NE(r.err.find("no error plots"), std::string::npos) << r.err;
}

TEST(CliReport, TheLogsOwnBookmarksAreInTheReportAndTheLogIsNotChanged) {
  const fs::path dir = freshDirectory("report-log-bookmarks");
  // A simulated mission with a bookmark the station recorded into it (/station/bookmark).
  const std::string log = (dir / "marked.mcap").string();
  {
    core::SimOptions sim = core::SimOptions::clean();
    sim.duration_s = 1.0;
    sim.seed = 3;
    core::SimulatedTrial trial(core::test::bundledScenario("paper-room"), sim);
    core::log::MissionRecorder recorder(log, {});
    while (auto e = trial.next()) recorder.record(e->event);
    recorder.recordBookmark(core::Stamp::fromSeconds(1.25), "wall lost", "the laser left the wall");
    recorder.close();
  }
  const std::string before = slurp(log);
  const fs::path html_path = dir / "report.html";
  const Result r = run({"report", log, "--out", html_path.string(), "--filter", "ekf"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("bookmarks"), 1);
  const std::string html = slurp(html_path);
  EXPECT_NE(html.find("wall lost"), std::string::npos);
  EXPECT_NE(html.find("the laser left the wall"), std::string::npos);
  EXPECT_EQ(slurp(log), before);
  // The report never goes over its input.
  EXPECT_EQ(run({"report", log, "--out", log}).code, 1);
  EXPECT_EQ(slurp(log), before);
}

}  // namespace
}  // namespace tankside::cli
