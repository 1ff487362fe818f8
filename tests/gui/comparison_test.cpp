// The Compare dock in the running station: A/B on the open log gives the figures
// `tankside-cli compare --init-from-truth` prints for the same two sets, and draws both runs'
// tracks on the map and their curves on the error plots over the station's own run; a
// re-run keeps the run before it on the plots; without a log the dock says why it cannot run.
#include <QCheckBox>
#include <QFile>
#include <QTableWidget>
#include <QTemporaryDir>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../core/pipeline/pipeline_test_log.h"
#include "cli_run.h"
#include "comparison_panel.h"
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
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

const core::TimeSeries* series(const PlotView* view, const std::string& label) {
  return testing::plotSeries(view, label);
}

class ComparisonTest : public testing::StationWindowTest {};

TEST_F(ComparisonTest, ABOnTheOpenLogHoldsCompareFiguresAndDrawsOverTheRun) {
  const std::string log = core::test::simulatedMissionLog("station-compare", 6.0, 11);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openLog(QString::fromStdString(log))) << window.messageText().toStdString();
  StationController& station = *window.controller();
  ASSERT_TRUE(waitFor([&] { return station.history().size() > 50 && !station.worker()->runProgress().running; }, 120000));
  const std::size_t tracks_before = window.mapView()->drawnReferenceTracks();

  ComparisonPanel& panel = *window.comparisonPanel();
  EXPECT_EQ(panel.log().toStdString(), log);
  panel.choose(0, ComparisonPanel::kInForce, "ekf");
  panel.choose(1, ComparisonPanel::kInForce, "fastslam");
  ASSERT_TRUE(panel.run()) << panel.statusText().toStdString();
  EXPECT_TRUE(panel.running());
  ASSERT_TRUE(waitFor([&] { return !panel.running(); }, 180000));
  ASSERT_EQ(panel.results().size(), 2u) << panel.statusText().toStdString();

  const cli::Result cli = cli::run({"compare", log, "--init-from-truth", "--filter", "ekf", "--filter-b", "fastslam"});
  ASSERT_EQ(cli.code, 0) << cli.err;
  const nlohmann::json both = nlohmann::json::parse(cli.out);
  const auto& metrics = core::comparisonMetrics();
  for (std::size_t row = 0; row < metrics.size(); ++row) {
    const std::string key = metrics[row].key;
    if (key == "runtime_s") continue;  // a time, not a result
    for (int column = 0; column < 2; ++column) {
      const nlohmann::json& value = both[column == 0 ? "a" : "b"]["result"][key];
      ASSERT_TRUE(value.is_number()) << key;
      EXPECT_EQ(core::comparisonValue(panel.results()[static_cast<std::size_t>(column)], key), value.get<double>())
          << key;
      EXPECT_EQ(panel.table()->item(static_cast<int>(row), column)->text(),
                QString::number(value.get<double>(), 'g', 4))
          << key;
    }
  }
  EXPECT_EQ(panel.table()->horizontalHeaderItem(1)->text(), "B: fastslam");
  EXPECT_EQ(panel.differencesText().toStdString(), "A and B differ in: slam.filter: A default, B fastslam");

  // Both runs over the station's own: on the map (whole tracks) and on the error plots.
  EXPECT_EQ(window.mapView()->drawnReferenceTracks(), tracks_before + 2);
  window.review()->refreshPlots();
  PlotView* position = window.plotPanel()->view("position_error");
  ASSERT_NE(position, nullptr);
  for (const core::ComparisonResult& r : panel.results()) {
    const core::TimeSeries* s = series(position, r.track.filter);
    ASSERT_NE(s, nullptr) << r.track.filter;
    EXPECT_GT(s->t_s.size(), r.track.rows.size() / 2);
    EXPECT_NE(series(position, r.track.filter + " 2-sigma"), nullptr);
    EXPECT_NE(series(window.plotPanel()->view("nees"), r.track.filter), nullptr);
  }
  EXPECT_NE(series(position, "ekf"), nullptr) << "the station's own run stays";

  // Hidden, then cleared: the overlays go, the station's run stays.
  panel.findChild<QCheckBox*>()->setChecked(false);
  window.review()->refreshPlots();
  EXPECT_EQ(window.mapView()->drawnReferenceTracks(), tracks_before);
  EXPECT_EQ(series(window.plotPanel()->view("position_error"), "A:ekf"), nullptr);
  panel.findChild<QCheckBox*>()->setChecked(true);
  EXPECT_EQ(window.mapView()->drawnReferenceTracks(), tracks_before + 2);
  panel.clear();
  EXPECT_TRUE(panel.results().empty());
  EXPECT_EQ(window.mapView()->drawnReferenceTracks(), tracks_before);
  EXPECT_EQ(panel.table()->item(0, 0)->text(), "");
}

TEST_F(ComparisonTest, ARerunShowsOverTheRunBeforeIt) {
  const std::string log = core::test::simulatedMissionLog("station-rerun", 5.0, 12);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openLog(QString::fromStdString(log))) << window.messageText().toStdString();
  StationController& station = *window.controller();
  ReviewController& review = *window.review();
  ASSERT_TRUE(waitFor([&] { return station.history().size() > 50 && !station.worker()->runProgress().running; }, 120000));
  review.refreshPlots();
  const core::TimeSeries* before = series(window.plotPanel()->view("position_error"), "ekf");
  ASSERT_NE(before, nullptr);
  const std::vector<double> old_error = before->value;

  // Believing the compass far worse changes the run; the old one stays on the plots.
  registry_.setFromText("slam.compass_sigma_rad", "0.5");
  // The re-run fills the history afresh: each state is a new one, the last one too.
  const core::StationStatePtr old_newest = station.history().newest();
  const core::Stamp old_end = old_newest->stamp;
  station.rerun();
  ASSERT_EQ(review.earlierTracks().size(), 1u);
  EXPECT_EQ(review.earlierTracks().front().filter, "earlier:ekf");
  ASSERT_TRUE(waitFor(
      [&] {
        const core::StationStatePtr newest = station.history().newest();
        return newest && newest != old_newest && newest->stamp >= old_end && !station.worker()->runProgress().running;
      },
      120000));
  QTest::qWait(200);
  review.refreshPlots();
  PlotView* position = window.plotPanel()->view("position_error");
  const core::TimeSeries* earlier = series(position, "earlier:ekf");
  ASSERT_NE(earlier, nullptr);
  EXPECT_EQ(earlier->value, old_error);
  const core::TimeSeries* now = series(position, "ekf");
  ASSERT_NE(now, nullptr);
  EXPECT_NE(now->value, old_error) << "the re-run ran with the new parameter";
  EXPECT_GE(window.mapView()->drawnReferenceTracks(), 2u);  // dead reckoning and the earlier run

  review.dropEarlierRun();
  review.refreshPlots();
  EXPECT_EQ(series(window.plotPanel()->view("position_error"), "earlier:ekf"), nullptr);
}

TEST_F(ComparisonTest, WithoutALogTheDockSaysWhyItCannotRun) {
  MainWindow window(registry_, logger_, settingsPath());
  ComparisonPanel& panel = *window.comparisonPanel();
  EXPECT_FALSE(panel.run());
  EXPECT_NE(panel.statusText().indexOf("No mission log"), -1) << panel.statusText().toStdString();
  EXPECT_FALSE(panel.running());

  // A preset that cannot be read is refused naming it, before anything runs.
  panel.setLog(QString::fromStdString(core::test::simulatedMissionLog("station-compare-bad", 2.0, 13)));
  const QString bad = dir_.filePath("bad.yaml");
  {
    QFile f(bad);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("fastslam:\n  particles: -4\n");
  }
  panel.choose(1, bad, "fastslam");
  EXPECT_FALSE(panel.run());
  EXPECT_NE(panel.statusText().indexOf("B cannot run"), -1) << panel.statusText().toStdString();
  EXPECT_NE(panel.statusText().indexOf("bad.yaml"), -1) << panel.statusText().toStdString();
  EXPECT_FALSE(panel.running());
}

}  // namespace
}  // namespace tankside::gui
