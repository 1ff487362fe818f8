// The review parts in the running station, on a recorded simulated mission: the plots hold
// the whole series the history keeps (one point per state) with the timeline's cursor marked;
// after a seek back every review view shows the state at the cursor; a PNG and a mission
// report exported from the window hold what the window shows; a log without truth gets no
// error plots and says why.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <QTemporaryDir>
#include <gtest/gtest.h>

#include "../core/pipeline/pipeline_test_log.h"
#include "camera_view.h"
#include "gui_test_support.h"
#include "main_window.h"
#include "map_view.h"
#include "plot_panel.h"
#include "plot_series.h"
#include "plot_view.h"
#include "review_controller.h"
#include "station_controller.h"
#include "station_parameters.h"
#include "station_window_test.h"
#include "tankside/core/eval/trajectory_metrics.h"
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

std::string slurp(const QString& path) {
  std::ifstream in(path.toStdString(), std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::size_t pointCount(const std::string& html, const std::string& attribute) {
  const auto at = html.find(attribute);
  if (at == std::string::npos) return 0;
  const auto start = html.find("points=\"", at) + 8;
  std::istringstream in(html.substr(start, html.find('"', start) - start));
  std::size_t n = 0;
  for (std::string pair; in >> pair;) ++n;
  return n;
}

// The times of the states the history holds, each once.
std::size_t distinctStates(const core::StateHistory& history) {
  std::set<core::Stamp> stamps;
  if (const auto last = history.lastStamp()) {
    for (const auto& p : history.track(*last)) stamps.insert(p.stamp);
  }
  return stamps.size();
}

const core::TimeSeries* series(const PlotView* view, const std::string& label) {
  return testing::plotSeries(view, label);
}

using StationReviewTest = testing::StationWindowTest;

TEST_F(StationReviewTest, PlotsHoldTheRunWithTheCursorAndEveryViewFollowsASeekBack) {
  const std::string log = core::test::simulatedMissionLog("station-review", 8.0, 7);
  MainWindow window(registry_, logger_, dir_.filePath("layout.ini"));
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  EXPECT_EQ(window.plotPanel()->plotCount(), 5u);  // the tabs are there before any data
  ASSERT_TRUE(window.openLog(QString::fromStdString(log))) << window.messageText().toStdString();
  StationController& station = *window.controller();
  ReviewController& review = *window.review();
  station.setRate(4.0);
  ASSERT_TRUE(waitFor([&] { return station.cursor().seconds() > 6.5; }, 90000)) << station.cursor().seconds();
  station.setPaused(true);
  ASSERT_TRUE(waitFor([&] { return !station.worker()->catchingUp(); }, 10000));
  station.tickNow();
  review.refreshPlots();

  // The whole series kept: one point per state of the history, not one instant.
  const std::size_t states = distinctStates(station.history());
  ASSERT_GT(states, 100u);
  EXPECT_EQ(review.recorder().statesRecorded(), states);
  PlotView* position = window.plotPanel()->view("position_error");
  ASSERT_NE(position, nullptr);
  const core::TimeSeries* ekf = series(position, "ekf");
  ASSERT_NE(ekf, nullptr);
  EXPECT_EQ(ekf->t_s.size(), states);
  const core::TimeSeries* dr = series(position, "deadreckon");
  ASSERT_NE(dr, nullptr) << "the dead reckoning run beside the filter";
  EXPECT_EQ(dr->t_s.size(), states);
  EXPECT_GT(*std::max_element(dr->value.begin(), dr->value.end()), 0.0);
  // The error is the estimate's distance from the truth at the state's time.
  const core::StationStatePtr newest = station.history().newest();
  ASSERT_TRUE(newest && newest->snapshot && newest->snapshot->truth);
  EXPECT_NEAR(ekf->value.back(),
              (newest->snapshot->world_from_body.translation() - newest->snapshot->truth->translation()).norm(), 1e-9);
  EXPECT_TRUE(review.truthNote().isEmpty());
  EXPECT_FALSE(window.plotPanel()->view("laser_range")->plot().series.empty());
  EXPECT_FALSE(window.plotPanel()->view("vo_score")->plot().series.empty());

  // Seek back: every view shows the state at the cursor, the plots keep the whole pass.
  const core::Stamp target = core::Stamp::fromSeconds(3.0);
  station.seek(target);
  ASSERT_TRUE(waitFor([&] { return !station.worker()->catchingUp(); }, 30000));
  QTest::qWait(100);
  station.tickNow();
  review.refreshPlots();
  const core::StationStatePtr shown = station.shownState();
  ASSERT_TRUE(shown && shown->snapshot);
  EXPECT_LE(shown->stamp, target);
  EXPECT_GT(shown->stamp.seconds(), 2.9);
  EXPECT_EQ(review.shownState(), shown);
  for (const char* key : {"position_error", "heading_error", "nees", "laser_range", "vo_score"}) {
    PlotView* view = window.plotPanel()->view(key);
    ASSERT_NE(view, nullptr) << key;
    ASSERT_TRUE(view->cursorTime()) << key;
    // The plots count from the log's first stamp.
    EXPECT_DOUBLE_EQ(*view->cursorTime(), shown->stamp.seconds() - review.plotOrigin()) << key;
    const auto [t0, t1] = view->visibleTimeRange();
    EXPECT_LE(t0, *view->cursorTime()) << key;
    EXPECT_GE(t1, *view->cursorTime()) << key;
  }
  const core::TimeSeries* ekf_after = series(position, "ekf");
  ASSERT_NE(ekf_after, nullptr);
  EXPECT_GE(ekf_after->t_s.size(), states) << "the plot keeps the pass beyond the re-run";
  EXPECT_GT(ekf_after->t_s.back(), 6.0);
  // The map: the estimate at the cursor, the dead-reckoning track up to it, the current scan.
  const auto drawn = window.mapView()->drawnEstimate();
  ASSERT_TRUE(drawn.has_value());
  EXPECT_EQ(drawn->translation(), shown->snapshot->world_from_body.translation());
  EXPECT_EQ(window.mapView()->drawnReferenceTracks(), 1u);
  EXPECT_GT(window.mapView()->drawnScanPoints(), 10u);
  EXPECT_EQ(window.mapView()->drawnScanLines(), shown->snapshot->lines.size());
  EXPECT_EQ(window.mapView()->drawnCorners(), shown->snapshot->corners.size());
  // The downward picture: the VO template and its match, computed from that very picture.
  // A state of the past keeps its stamps, not its pictures: the station reads the picture back
  // from the log, and the overlay is drawn over exactly that one.
  ASSERT_TRUE(shown->vo && shown->downward_stamp);
  EXPECT_EQ(*shown->downward_stamp, shown->vo->header.capture);
  // The picture drawn before the seek stays until the one read back replaces it: wait for that
  // one, not for any picture (on a slow machine the read-back takes a while).
  ASSERT_TRUE(waitFor(
      [&] { return station.drawnDownward() && station.drawnDownward()->header.capture == shown->vo->header.capture; },
      10000))
      << "the picture at the cursor was not read back";
  EXPECT_EQ(window.downwardCamera()->frameStamp(), shown->vo->header.capture);
  EXPECT_EQ(window.downwardCamera()->overlayRects().size(), 2u);
  EXPECT_TRUE(window.downwardCamera()->overlayCaption().contains(QString::number(shown->vo->shift.score, 'f', 3)))
      << window.downwardCamera()->overlayCaption().toStdString();

  // PNG of the map at twice the window's width, and of a plot at a chosen width.
  const QString map_png = dir_.filePath("map.png");
  review.exportViewPng("map", 2 * window.mapView()->width(), map_png);
  QImage map;
  ASSERT_TRUE(map.load(map_png));
  EXPECT_EQ(map.width(), 2 * window.mapView()->width());
  EXPECT_NEAR(static_cast<double>(map.height()) / map.width(),
              static_cast<double>(window.mapView()->height()) / window.mapView()->width(), 0.01);
  EXPECT_GT(testing::fractionUnlike(map, QColor::fromRgbF(0.07, 0.09, 0.13)), 0.02);  // more than background
  const QString plot_png = dir_.filePath("plot.png");
  review.exportViewPng("position_error", 1000, plot_png);
  QImage plot;
  ASSERT_TRUE(plot.load(plot_png));
  EXPECT_EQ(plot.width(), 1000);
  EXPECT_GT(testing::fractionUnlike(plot, Qt::white), 0.01);
  EXPECT_THROW(review.exportViewPng("periscope", 100, dir_.filePath("x.png")), std::runtime_error);

  // The report: the metrics of the plotted run, the tracks drawn point for point.
  const QString report_path = dir_.filePath("report.html");
  review.exportReport(report_path.toStdString());
  const std::string html = slurp(report_path);
  const core::FilterTrack* estimate = review.recorder().estimateTrack();
  ASSERT_NE(estimate, nullptr);
  EXPECT_EQ(pointCount(html, "data-track=\"" + estimate->filter + "\""), estimate->rows.size());
  EXPECT_EQ(pointCount(html, "data-track=\"deadreckon\""), review.recorder().deadReckoningTrack()->rows.size());
  EXPECT_GE(pointCount(html, "data-track=\"truth\""), 100u);
  const core::TrajectoryMetrics metrics = core::evaluateTrajectory(estimate->rows, review.recorder().data().truth);
  ASSERT_TRUE(metrics.ate_rmse_m.has_value());
  const std::string cell = "data-filter=\"" + estimate->filter + "\" data-metric=\"ate_rmse_m\" data-value=\"";
  const auto at = html.find(cell);
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::stod(html.substr(at + cell.size(), 30)), *metrics.ate_rmse_m, 1e-12 * (1 + *metrics.ate_rmse_m));
  EXPECT_NE(html.find("<code>laser.segments</code>"), std::string::npos);
  EXPECT_NE(html.find("data-series=\"" + estimate->filter + " 2-sigma\""), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);  // the map, inline

  // The plots' visible data as CSV.
  const QString csv_path = dir_.filePath("plots.csv");
  review.exportPlotCsv(csv_path.toStdString());
  const std::string csv = slurp(csv_path);
  EXPECT_EQ(csv.rfind("plot,series,t_s,value\n", 0), 0u);
  EXPECT_NE(csv.find("\nposition_error," + estimate->filter + ","), std::string::npos);
  EXPECT_NE(csv.find("\nvo_score,used,"), std::string::npos);
}

TEST_F(StationReviewTest, ALogWithoutTruthHasNoErrorPlotsAndSaysWhy) {
  // The same kind of mission with its ground truth left out.
  const std::string log = dir_.filePath("no-truth.mcap").toStdString();
  {
    core::SimOptions sim = core::SimOptions::clean();
    sim.duration_s = 3.0;
    sim.seed = 3;
    core::SimulatedTrial trial(core::test::bundledScenario("paper-room"), sim);
    core::log::MissionRecorder recorder(log, {});
    while (auto e = trial.next()) {
      if (std::holds_alternative<core::GroundTruthPose>(e->event) ||
          std::holds_alternative<core::GroundTruthLandmark>(e->event)) {
        continue;
      }
      recorder.record(e->event);
    }
    recorder.close();
  }
  MainWindow window(registry_, logger_, dir_.filePath("layout.ini"));
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openLog(QString::fromStdString(log))) << window.messageText().toStdString();
  StationController& station = *window.controller();
  station.setRate(4.0);
  ASSERT_TRUE(waitFor([&] { return station.cursor().seconds() > 1.5; }, 60000));
  window.review()->refreshPlots();
  for (const char* key : {"position_error", "heading_error", "nees"}) {
    const PlotView* view = window.plotPanel()->view(key);
    ASSERT_NE(view, nullptr);
    EXPECT_TRUE(view->plot().series.empty()) << key;
    EXPECT_NE(view->plot().empty_reason.find("truth"), std::string::npos) << key;
  }
  EXPECT_FALSE(window.plotPanel()->view("laser_range")->plot().series.empty());
  EXPECT_TRUE(window.review()->truthNote().contains("no ground truth"));
  EXPECT_EQ(window.plotPanel()->note(), window.review()->truthNote());
}

}  // namespace
}  // namespace tankside::gui
