// What the map frames when the station opens a mission log: the tank, drawn from the outline
// the log carries (tankside-cli sim writes it), and for an older log without one, the extent
// of its tracks and landmarks, never the whole default grid.
#include <gtest/gtest.h>

#include <QApplication>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>
#include <QWheelEvent>

#include "../core/pipeline/pipeline_test_log.h"
#include "cli_run.h"
#include "gui_test_support.h"
#include "main_window.h"
#include "map_view.h"
#include "station_controller.h"
#include "station_parameters.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/scenario_loader.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

class MapFramingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(dir_.isValid());
    core::defineCoreParameters(registry_);
    defineStationParameters(registry_);
  }
  QTemporaryDir dir_;
  core::ParameterRegistry registry_;
  core::Logger logger_;
};

struct Box {
  Eigen::Vector2d min_m;
  Eigen::Vector2d max_m;
};

Box boundsOf(const std::vector<Eigen::Vector2d>& points) {
  Box b{points.front(), points.front()};
  for (const auto& p : points) {
    b.min_m = b.min_m.cwiseMin(p);
    b.max_m = b.max_m.cwiseMax(p);
  }
  return b;
}

// The framed extent holds `content`, centred, and is tight on it: its height is what
// fitView() makes of the content's size at the view's aspect (the larger of the half height
// and the half width over the aspect, plus 0.3 m, plus 10 %).
void expectFramedOn(const MapView::Extent& framed, const Box& content) {
  EXPECT_LE(framed.min_m.x(), content.min_m.x());
  EXPECT_LE(framed.min_m.y(), content.min_m.y());
  EXPECT_GE(framed.max_m.x(), content.max_m.x());
  EXPECT_GE(framed.max_m.y(), content.max_m.y());
  const Eigen::Vector2d framed_size = framed.max_m - framed.min_m;
  const Eigen::Vector2d content_size = content.max_m - content.min_m;
  const double aspect = framed_size.x() / framed_size.y();
  const double expected_height =
      2.0 * 1.1 * (std::max(0.5 * content_size.y(), 0.5 * content_size.x() / aspect) + 0.3);
  EXPECT_NEAR(framed_size.y(), expected_height, 1e-6)
      << "framed " << framed_size.transpose() << " for " << content_size.transpose();
  const Eigen::Vector2d framed_centre = 0.5 * (framed.min_m + framed.max_m);
  const Eigen::Vector2d content_centre = 0.5 * (content.min_m + content.max_m);
  EXPECT_LT((framed_centre - content_centre).norm(), 1e-6);
}

TEST_F(MapFramingTest, ASimulatedLogFramesTheTankItsOutlineDraws) {
  const std::string log = dir_.filePath("sim.mcap").toStdString();
  const auto sim =
      cli::run({"sim", "--scenario", "paper-room", "--duration", "3", "--seed", "3", "--out", log});
  ASSERT_EQ(sim.code, 0) << sim.err;
  MainWindow window(registry_, logger_, dir_.filePath("layout.ini"));
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openLog(QString::fromStdString(log))) << window.messageText().toStdString();
  StationController& station = *window.controller();
  ASSERT_TRUE(waitFor([&] { return station.history().size() > 10; }, 60000));
  station.tickNow();

  const core::Scenario scenario = core::loadScenarioFile(
      core::resolveScenario("paper-room", core::bundledScenarioDirectories()));
  ASSERT_EQ(station.description().outline_m.size(), 1u + scenario.pillars_m.size());
  EXPECT_EQ(station.description().outline_m.front(), scenario.walls_m);
  // Framed when the log opened, at the view's size then (the window's layout may have changed
  // its aspect since): the whole tank, centred, filling most of the view.
  const Box tank = boundsOf(scenario.walls_m);
  const MapView::Extent shown = window.mapView()->framedExtent();
  EXPECT_TRUE((shown.min_m.array() <= tank.min_m.array()).all() && (shown.max_m.array() >= tank.max_m.array()).all())
      << shown.min_m.transpose() << " .. " << shown.max_m.transpose();
  EXPECT_LT((0.5 * (shown.min_m + shown.max_m) - 0.5 * (tank.min_m + tank.max_m)).norm(), 1e-6);
  const Eigen::Vector2d fill = (tank.max_m - tank.min_m).cwiseQuotient(shown.max_m - shown.min_m);
  EXPECT_GT(fill.maxCoeff(), 0.5) << fill.transpose();
  // Fit map (what opening the log did) at the view's size now: tight on the tank.
  window.mapView()->fitView();
  expectFramedOn(window.mapView()->framedExtent(), tank);
  // Not the default grid's 2 x 10 m either.
  const MapView::Extent framed = window.mapView()->framedExtent();
  EXPECT_LT((framed.max_m - framed.min_m).maxCoeff(),
            2.0 * (boundsOf(scenario.walls_m).max_m - boundsOf(scenario.walls_m).min_m).maxCoeff());
}

TEST_F(MapFramingTest, AnOlderLogWithoutItsTankFramesItsTrack) {
  // Recorded without metadata, as logs were before the outline: no /tank/outline.
  const std::string log = core::test::simulatedMissionLog("map-framing-old", 4.0, 5);
  MainWindow window(registry_, logger_, dir_.filePath("layout.ini"));
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openLog(QString::fromStdString(log))) << window.messageText().toStdString();
  StationController& station = *window.controller();
  EXPECT_TRUE(station.description().outline_m.empty());
  // The pre-run to the end of the log; then the map frames what the run drew.
  ASSERT_TRUE(waitFor(
      [&] {
        station.tickNow();
        return station.history().lastStamp() && station.history().lastStamp()->seconds() > 3.9 &&
               !station.worker()->runProgress().running;
      },
      90000));
  QTest::qWait(50);
  station.tickNow();
  std::vector<Eigen::Vector2d> content;
  for (const auto& p : station.history().track(*station.history().lastStamp())) {
    content.push_back(p.estimate.translation());
    if (p.truth) content.push_back(p.truth->translation());
  }
  for (const auto& l : station.history().newest()->snapshot->landmarks)
    content.push_back(l.position_m);
  ASSERT_GT(content.size(), 50u);
  expectFramedOn(window.mapView()->framedExtent(), boundsOf(content));
  const MapDisplayOptions defaults;
  const MapView::Extent framed = window.mapView()->framedExtent();
  EXPECT_LT((framed.max_m - framed.min_m).y(), defaults.grid_extent_m)
      << "not the whole default grid";
}

TEST_F(MapFramingTest, AReLayoutFitsTheTankAgainUnlessTheUserMovedTheView) {
  const std::vector<Eigen::Vector2d> walls{{0.0, 0.0}, {6.0, 0.0}, {6.0, 3.0}, {0.0, 3.0}};
  const Box tank = boundsOf(walls);
  MapView map;
  map.resize(800, 600);
  map.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&map));
  map.setTank({walls});
  expectFramedOn(map.framedExtent(), tank);
  EXPECT_TRUE(map.keepsFitting());

  // Narrower than the tank's aspect: the fit follows, the tank stays whole and centred.
  map.resize(340, 600);
  ASSERT_TRUE(waitFor([&] { return map.width() == 340; }));
  expectFramedOn(map.framedExtent(), tank);
  map.resize(900, 300);
  ASSERT_TRUE(waitFor([&] { return map.width() == 900 && map.height() == 300; }));
  expectFramedOn(map.framedExtent(), tank);

  // The user zooms in: a re-layout keeps the view the user chose.
  auto* vtk_widget = map.findChild<QVTKOpenGLNativeWidget*>();
  ASSERT_NE(vtk_widget, nullptr);
  const QPoint centre(vtk_widget->width() / 2, vtk_widget->height() / 2);
  QWheelEvent wheel(centre, vtk_widget->mapToGlobal(centre), QPoint(), QPoint(0, 120), Qt::NoButton,
                    Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(vtk_widget, &wheel);
  const MapView::Extent zoomed = map.framedExtent();
  ASSERT_FALSE(map.keepsFitting()) << "the wheel did not zoom the view";
  map.resize(700, 500);
  ASSERT_TRUE(waitFor([&] { return map.width() == 700 && map.height() == 500; }));
  EXPECT_NEAR((map.framedExtent().max_m - map.framedExtent().min_m).y(), (zoomed.max_m - zoomed.min_m).y(), 1e-9);
  EXPECT_FALSE(map.keepsFitting());
  // Fit map gives the fitting back.
  map.fitView();
  EXPECT_TRUE(map.keepsFitting());
  expectFramedOn(map.framedExtent(), tank);
}

}  // namespace
}  // namespace tankside::gui
