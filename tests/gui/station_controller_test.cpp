// The station's spine driven through the real window: a mission log opened, played, sought
// back; the demo's responsiveness.
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <thread>

#include <QElapsedTimer>
#include <QPushButton>
#include <QTemporaryDir>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../core/pipeline/pipeline_test_log.h"
#include "camera_view.h"
#include "cli_run.h"
#include "gui_test_support.h"
#include "main_window.h"
#include "map_view.h"
#include "responsiveness_probe.h"
#include "station_controller.h"
#include "station_parameters.h"
#include "station_window_test.h"
#include "tankside/core/eval/trajectory_metrics.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_parameters.h"
#include "timeline.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

using StationTest = testing::StationWindowTest;

TEST_F(StationTest, OpensALogRunsItWholeAndSeeksBackWithoutReRunning) {
  const std::string log = core::test::simulatedMissionLog("station-seek", 8.0, 5);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openLog(QString::fromStdString(log))) << window.messageText().toStdString();
  StationController& station = *window.controller();
  Timeline& timeline = *window.timeline();
  EXPECT_TRUE(window.recentFiles().contains(QFileInfo(QString::fromStdString(log)).absoluteFilePath()));
  EXPECT_FALSE(station.isLive());
  // The pre-run: the pipeline over the whole log, its progress on the timeline until done.
  bool saw_progress = false;
  double most = 0.0;
  ASSERT_TRUE(waitFor([&] {
    if (timeline.runProgressVisible()) {
      saw_progress = true;
      most = std::max(most, timeline.runProgressFraction());
    }
    return !station.worker()->runProgress().running && station.sourceSummary().contains("at the end");
  }, 120000)) << station.sourceSummary().toStdString();
  station.tickNow();
  EXPECT_TRUE(saw_progress);
  EXPECT_GT(most, 0.0);
  EXPECT_FALSE(timeline.runProgressVisible());
  ASSERT_TRUE(station.history().lastStamp().has_value());
  EXPECT_GT(station.history().lastStamp()->seconds(), 7.9);

  station.setPaused(true);
  const core::PipelineCounters before = station.worker()->counters();
  const core::Stamp target = core::Stamp::fromSeconds(2.0);
  station.seek(target);
  EXPECT_FALSE(station.worker()->catchingUp());  // a lookup: nothing is re-run
  station.tickNow();
  const core::StationStatePtr shown = station.shownState();
  ASSERT_TRUE(shown);
  EXPECT_LE(shown->stamp, target);
  EXPECT_GT(shown->stamp.seconds(), 1.9);
  EXPECT_EQ(shown, station.history().at(station.cursor()));
  // The map draws exactly the estimate of the state at the cursor, and its track ends there.
  const auto drawn = window.mapView()->drawnEstimate();
  ASSERT_TRUE(drawn.has_value());
  EXPECT_EQ(drawn->translation(), shown->snapshot->world_from_body.translation());
  EXPECT_EQ(drawn->theta(), shown->snapshot->world_from_body.theta());
  EXPECT_GT(window.mapView()->estimateTrackLength(), 2u);
  EXPECT_LT(window.mapView()->estimateTrackLength(), 60u);  // 2 s of track, not the 8 s run
  // The history let this state's pictures go (older than its window): they are read back from
  // the log at the state's stamps and drawn with the overlay computed from that very picture.
  EXPECT_FALSE(shown->forward);
  ASSERT_TRUE(shown->forward_stamp.has_value());
  ASSERT_TRUE(shown->downward_stamp.has_value());
  ASSERT_TRUE(waitFor([&] {
    return station.drawnForward() && station.drawnForward()->header.capture == *shown->forward_stamp &&
           station.drawnDownward() && station.drawnDownward()->header.capture == *shown->downward_stamp;
  }, 10000));
  EXPECT_EQ(station.shownState(), shown);
  EXPECT_EQ(station.drawnForward()->header.capture, *shown->forward_stamp);
  EXPECT_EQ(station.drawnDownward()->header.capture, *shown->downward_stamp);
  ASSERT_TRUE(window.forwardCamera()->hasFrame());
  EXPECT_EQ(window.forwardCamera()->frameStamp(), *shown->forward_stamp);
  ASSERT_TRUE(window.forwardCamera()->overlayStamp().has_value());
  EXPECT_EQ(*window.forwardCamera()->overlayStamp(), window.forwardCamera()->frameStamp());
  EXPECT_EQ(shown->laser_stamp, *shown->forward_stamp);
  EXPECT_GE(window.forwardCamera()->overlayCount(), 20u);
  EXPECT_EQ(window.downwardCamera()->frameStamp(), *shown->downward_stamp);
  // Paused: the picture is the state at the cursor, not a stale live one.
  EXPECT_FALSE(window.forwardCamera()->isStale());
  window.grab().save(QStringLiteral(TANKSIDE_BINARY_DIR "/gui_test_replay.png"));

  // Scrubbing and playing go through the history too: still nothing re-run.
  station.scrub(core::Stamp::fromSeconds(1.0));
  station.tickNow();
  EXPECT_LE(station.shownState()->stamp.seconds(), 1.0);
  EXPECT_EQ(window.mapView()->drawnEstimate()->translation(),
            station.shownState()->snapshot->world_from_body.translation());
  station.setRate(4.0);
  station.setPaused(false);
  ASSERT_TRUE(waitFor([&] { return station.cursor().seconds() > 3.0; }, 20000)) << station.cursor().seconds();
  EXPECT_EQ(station.worker()->counters().events, before.events);
  EXPECT_EQ(station.worker()->counters().seeks, before.seeks);
}

TEST_F(StationTest, ACancelledPreRunKeepsWhatItRanAndASeekPastItCarriesItOn) {
  const std::string log = core::test::simulatedMissionLog("station-cancel", 8.0, 9);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openLog(QString::fromStdString(log))) << window.messageText().toStdString();
  StationController& station = *window.controller();
  station.setPaused(true);
  ASSERT_TRUE(waitFor([&] {
    return window.timeline()->runProgressVisible() && station.history().lastStamp() &&
           station.history().lastStamp()->seconds() > 1.0;
  }, 60000));
  auto* cancel = window.timeline()->findChild<QPushButton*>("timeline_run_cancel");
  ASSERT_NE(cancel, nullptr);
  ASSERT_TRUE(cancel->isVisible());
  window.grab().save(QStringLiteral(TANKSIDE_BINARY_DIR "/gui_test_prerun.png"));
  QTest::mouseClick(cancel, Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return !station.worker()->runProgress().running; }, 10000));
  const std::size_t kept = station.history().size();
  const core::Stamp ran_to = station.history().lastStamp().value();
  EXPECT_LT(ran_to.seconds(), 7.0);
  const core::StationStatePtr early = station.history().at(core::Stamp::fromSeconds(0.2));
  QTest::qWait(300);
  EXPECT_EQ(station.history().size(), kept);  // stopped, and nothing lost
  EXPECT_EQ(station.history().lastStamp(), ran_to);
  EXPECT_FALSE(window.timeline()->runProgressVisible());
  auto* run_on = window.timeline()->findChild<QPushButton*>("timeline_run_on");
  ASSERT_NE(run_on, nullptr);
  EXPECT_TRUE(run_on->isVisible());
  window.grab().save(QStringLiteral(TANKSIDE_BINARY_DIR "/gui_test_cancelled.png"));

  station.seek(core::Stamp::fromSeconds(0.2));
  station.tickNow();
  EXPECT_EQ(station.shownState(), early);
  EXPECT_EQ(window.mapView()->drawnEstimate()->translation(), early->snapshot->world_from_body.translation());

  // Past what was run: the run carries on to there (not from the start), then holds.
  station.seek(core::Stamp::fromSeconds(7.5));
  EXPECT_TRUE(station.worker()->runProgress().running || station.worker()->catchingUp());
  ASSERT_TRUE(waitFor([&] { return !station.worker()->runProgress().running; }, 60000));
  station.tickNow();
  EXPECT_GT(station.history().lastStamp()->seconds(), 7.4);
  EXPECT_LT(station.history().lastStamp()->seconds(), 7.5);
  // The same snapshot as before the run went on (its pictures were let go long before).
  EXPECT_EQ(station.history().at(core::Stamp::fromSeconds(0.2))->snapshot, early->snapshot);
  EXPECT_EQ(station.worker()->counters().restarts, 0u);
  EXPECT_EQ(station.shownState(), station.history().at(core::Stamp::fromSeconds(7.5)));
}

TEST_F(StationTest, TheReplayGivesTheTrajectoryOfTheCliBitForBit) {
  const std::string log = core::test::simulatedMissionLog("station-cli", 6.0, 7);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openLog(QString::fromStdString(log)));
  StationController& station = *window.controller();
  station.setRate(10.0);
  ASSERT_TRUE(waitFor([&] {
    const auto s = station.worker()->latest();
    return s && s->stamp.seconds() > 5.99 && !station.worker()->catchingUp() &&
           station.sourceSummary().contains("at the end");
  }, 120000)) << station.sourceSummary().toStdString();
  const core::SensorPipeline* replay = station.stopPipeline();
  ASSERT_NE(replay, nullptr);
  const core::TrajectoryMetrics station_metrics =
      core::evaluateTrajectory(replay->runner().trajectory(), replay->runner().truth());

  const cli::Result r = cli::run({"slam", log, "--filter", registry_.text("slam.filter"), "--init-from-truth"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json.at("steps").get<std::size_t>(), replay->runner().trajectory().size());
  // The JSON prints doubles so that they read back exactly: equal metrics over every row.
  EXPECT_EQ(json.at("ate_rmse_m").get<double>(), station_metrics.ate_rmse_m.value());
  EXPECT_EQ(json.at("max_error_m").get<double>(), station_metrics.max_error_m.value());
  EXPECT_EQ(json.at("final_error_m").get<double>(), station_metrics.final_error_m.value());
  EXPECT_EQ(json.at("nees_mean").get<double>(), station_metrics.nees_mean.value());
}

TEST_F(StationTest, AFileThatIsNoLogIsSaidSoAndTheDemoCarriesOn) {
  registry_.set("sim.floor.texel_m", 0.002);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.startDemo(core::loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"),
                               core::simOptionsFrom(registry_)));
  const QString foreign = dir_.filePath("foreign.mcap");
  {
    QFile f(foreign);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("no MCAP magic here");
  }
  EXPECT_FALSE(window.openLog(foreign));
  EXPECT_TRUE(window.messageText().contains("foreign.mcap")) << window.messageText().toStdString();
  EXPECT_TRUE(window.messageText().contains("carries on")) << window.messageText().toStdString();
  EXPECT_TRUE(window.controller()->isLive());  // the demo still runs
  ASSERT_TRUE(waitFor([&] { return window.forwardCamera()->hasFrame(); }, 30000));
}

TEST_F(StationTest, TheStaleMarkAppearsWhenFramesStop) {
  registry_.set("sim.floor.texel_m", 0.002);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.startDemo(core::loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"),
                               core::simOptionsFrom(registry_)));
  ASSERT_TRUE(waitFor([&] { return window.forwardCamera()->hasFrame(); }, 30000));
  window.forwardCamera()->setStaleAfterMs(300);
  EXPECT_FALSE(window.forwardCamera()->isStale());
  window.controller()->closeSource();  // the frames stop: nothing new is drawn
  ASSERT_TRUE(waitFor([&] { return window.forwardCamera()->isStale(); }, 3000));
  const QImage shown = window.forwardCamera()->grab().toImage();
  // The red STALE frame around the picture.
  int red = 0;
  for (int x = 0; x < shown.width(); ++x) {
    for (int y = 0; y < shown.height(); ++y) {
      const QRgb p = shown.pixel(x, y);
      red += qRed(p) > 240 && qGreen(p) > 100 && qGreen(p) < 140 && qBlue(p) < 110 ? 1 : 0;
    }
  }
  EXPECT_GT(red, 200);
}

// The demo for 30 s: the GUI thread never stalls > 100 ms, the state drawn is never older
// than 200 ms (architecture.md, "Threads").
TEST_F(StationTest, TheDemoStaysResponsiveFor30Seconds) {
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.startDemo(core::loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"),
                               core::simOptionsFrom(registry_)));
  ASSERT_TRUE(waitFor([&] { return window.controller()->shownState() != nullptr; }, 30000));
  ResponsivenessProbe& probe = *window.controller()->probe();
  probe.reset();
  QElapsedTimer run;
  run.start();
  waitFor([&] { return run.elapsed() > 30000; }, 40000);
  double load[1] = {0.0};
  const bool measured = getloadavg(load, 1) == 1;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::cout << "demo 30 s: worst GUI stall " << probe.worstStallMs() << " ms, worst drawn state age "
            << probe.worstDrawnAgeMs() << " ms, load average " << load[0] << " on " << cores << " cores\n";
  // Wall-clock bounds say nothing about the station on a machine whose cores other work
  // holds: there the test says what it measured and is skipped, visibly.
  if (!measured || load[0] > static_cast<double>(cores)) {
    GTEST_SKIP() << "load average " << load[0] << " on " << cores << " cores: measured a worst GUI stall of "
                 << probe.worstStallMs() << " ms and a worst drawn state age of " << probe.worstDrawnAgeMs()
                 << " ms, not compared with the 100 ms and 200 ms bounds";
  }
  EXPECT_LT(probe.worstStallMs(), 100.0);
  EXPECT_LT(probe.worstDrawnAgeMs(), 200.0);
}

}  // namespace
}  // namespace tankside::gui
