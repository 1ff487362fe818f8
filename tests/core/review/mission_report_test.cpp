#include "tankside/core/review/mission_report.h"

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

MissionReport sample() {
  MissionReport report;
  report.title = "Mission report: trial.mcap";
  report.source = "/tmp/trial.mcap";
  report.generator = "tankside-cli test";
  ReportFilterRow ekf;
  ekf.filter = "ekf";
  ekf.steps = 120;
  ekf.landmarks = 4;
  ekf.metrics.ate_rmse_m = 0.1234567890123;
  ekf.metrics.nees_mean = 2.5;
  report.filters.push_back(ekf);
  ReviewData data;
  data.truth = {{0.0, Pose2(0, 0, 0)}, {1.0, Pose2(1, 0, 0)}};
  data.tracks.push_back({"ekf", {TrajectoryRow{0.0, Pose2(0, 0.1, 0), Eigen::Matrix3d::Identity() * 0.01},
                                 TrajectoryRow{1.0, Pose2(1, 0.1, 0), Eigen::Matrix3d::Identity() * 0.01}}});
  report.map = mapDrawingFrom(data, {}, {{2.0, 2.0}});
  report.plots = reviewPlots(data);
  report.parameters = {{"ekf.gate_m", "0.5"}};
  report.statistics = {{"forward_frame events", "360"}};
  report.bookmarks = {{4.5, "<first corner>", "seen & kept"}};
  report.notes = {"the log has no forward camera calibration"};
  return report;
}

TEST(MissionReport, OneSelfContainedPageWithEveryPart) {
  const std::string html = renderMissionReportHtml(sample());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);   // nothing loaded from elsewhere
  EXPECT_EQ(html.find("href="), std::string::npos);
  // Metrics machine-readable with every digit; a missing one is null.
  EXPECT_NE(html.find("data-filter=\"ekf\" data-metric=\"ate_rmse_m\" data-value=\"0.1234567890123\""),
            std::string::npos);
  EXPECT_NE(html.find("data-metric=\"final_error_m\" data-value=\"null\">n/a<"), std::string::npos);
  EXPECT_NE(html.find("data-metric=\"steps\" data-value=\"120\""), std::string::npos);
  // The map (truth and ekf tracks), the five plots, the tables.
  EXPECT_EQ(count(html, "class=\"map\""), 1u);
  EXPECT_NE(html.find("data-track=\"truth\""), std::string::npos);
  EXPECT_NE(html.find("data-track=\"ekf\""), std::string::npos);
  for (const char* key : {"position_error", "heading_error", "nees", "laser_range", "vo_score"}) {
    EXPECT_EQ(count(html, std::string("data-plot=\"") + key + "\""), 1u) << key;
  }
  EXPECT_NE(html.find("<code>ekf.gate_m</code></td><td>0.5</td>"), std::string::npos);
  EXPECT_NE(html.find("forward_frame events"), std::string::npos);
  EXPECT_NE(html.find("&lt;first corner&gt;</td><td>seen &amp; kept"), std::string::npos);
  EXPECT_NE(html.find("the log has no forward camera calibration"), std::string::npos);
  EXPECT_NE(html.find("no forward frames"), std::string::npos);  // the laser plot says why it is empty
}

}  // namespace
}  // namespace tankside::core
