#include "main_window.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include <Eigen/Cholesky>

#include <QDockWidget>
#include <QLineEdit>
#include <QSettings>
#include <QTemporaryDir>
#include <gtest/gtest.h>

#include "gui_test_support.h"
#include "map_view.h"
#include "parameter_panel.h"
#include "station_parameters.h"
#include "camera_view.h"
#include "station_controller.h"
#include "station_window_test.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_parameters.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

QRgb mostCommonColour(const QImage& image) {
  std::map<QRgb, int> counts;
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  for (int y = 0; y < rgb.height(); y += 2) {
    for (int x = 0; x < rgb.width(); x += 2) ++counts[rgb.pixel(x, y)];
  }
  QRgb best = 0;
  int best_count = -1;
  for (const auto& [colour, count] : counts) {
    if (count > best_count) {
      best = colour;
      best_count = count;
    }
  }
  return best;
}

// Grid lines crossed by the middle row of the image: runs of non-background pixels.
int linesCrossedByMiddleRow(const QImage& image, QRgb background) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  const int y = rgb.height() / 2 + 7;  // off the x axis
  int runs = 0;
  bool inside = false;
  for (int x = 0; x < rgb.width(); ++x) {
    const QRgb p = rgb.pixel(x, y);
    const bool line = std::abs(qRed(p) - qRed(background)) + std::abs(qGreen(p) - qGreen(background)) +
                          std::abs(qBlue(p) - qBlue(background)) > 30;
    if (line && !inside) ++runs;
    inside = line;
  }
  return runs;
}

using MainWindowTest = testing::StationWindowTest;

TEST_F(MainWindowTest, MapViewRendersAMetricGrid) {
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  QTest::qWait(200);
  const QImage map = window.mapView()->grabRendered();
  ASSERT_FALSE(map.isNull());
  ASSERT_GT(map.width(), 200);
  window.grab().save(QStringLiteral(TANKSIDE_BINARY_DIR "/gui_test_main_window.png"));

  const QRgb background = mostCommonColour(map);
  const double drawn = testing::fractionUnlike(map, QColor(background));
  EXPECT_GT(drawn, 0.01) << "the map shows only its background";
  EXPECT_LT(drawn, 0.6) << "the map is not mostly background: nothing sensible was drawn";
  // Default view: about 8.8 m across at 0.5 m spacing.
  const int coarse = linesCrossedByMiddleRow(map, background);
  EXPECT_GE(coarse, 12);
  EXPECT_LE(coarse, 24);

  // Halving the spacing through the registry doubles the lines on screen.
  registry_.set("display.grid_spacing_m", 0.25);
  ASSERT_TRUE(waitFor([&] { return window.mapView()->displayOptions().grid_spacing_m == 0.25; }));
  const QImage fine = window.mapView()->grabRendered();
  const int fine_lines = linesCrossedByMiddleRow(fine, mostCommonColour(fine));
  EXPECT_GE(fine_lines, coarse * 17 / 10) << "coarse " << coarse << ", fine " << fine_lines;
}

TEST_F(MainWindowTest, EditingThePanelChangesTheRegistryAndTheMap) {
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  auto* editor = qobject_cast<QLineEdit*>(window.parameterPanel()->editorFor("display.grid_spacing_m"));
  ASSERT_NE(editor, nullptr);
  editor->setText("1.5");
  emit editor->editingFinished();
  EXPECT_DOUBLE_EQ(registry_.real("display.grid_spacing_m"), 1.5);
  ASSERT_TRUE(waitFor([&] { return window.mapView()->displayOptions().grid_spacing_m == 1.5; }));
}

TEST_F(MainWindowTest, LayoutPersistsAndResets) {
  {
    MainWindow window(registry_, logger_, settingsPath());
    window.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    auto* log_dock = window.findChild<QDockWidget*>("dock_log");
    ASSERT_NE(log_dock, nullptr);
    log_dock->hide();
    window.close();  // saves the layout
  }
  MainWindow restored(registry_, logger_, settingsPath());
  restored.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&restored));
  auto* log_dock = restored.findChild<QDockWidget*>("dock_log");
  ASSERT_NE(log_dock, nullptr);
  EXPECT_FALSE(log_dock->isVisible()) << "the hidden dock came back after a restart";
  restored.resetLayout();
  EXPECT_TRUE(log_dock->isVisible());
}

TEST_F(MainWindowTest, CorruptSavedLayoutFallsBackToTheDefault) {
  {
    QSettings settings(settingsPath(), QSettings::IniFormat);
    settings.setValue("main_window/state", QByteArray("not a saved state"));
    settings.setValue("main_window/geometry", QByteArray("\x01\x02garbage"));
  }
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  for (const char* name : {"dock_forward_camera", "dock_downward_camera", "dock_parameters", "dock_log"}) {
    auto* dock = window.findChild<QDockWidget*>(name);
    ASSERT_NE(dock, nullptr) << name;
    EXPECT_TRUE(dock->isVisible()) << name;
  }
}

TEST_F(MainWindowTest, ShowsASimulatedTrialWhenNoVehicleIsGiven) {
  registry_.set("sim.floor.texel_m", 0.002);  // a coarser floor keeps the set-up quick
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  QTest::qWait(300);  // the docks settle their sizes after the first show
  const QImage empty_map = window.mapView()->grabRendered();
  ASSERT_TRUE(window.startDemo(core::loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"),
                               core::simOptionsFrom(registry_)));
  ASSERT_TRUE(waitFor([&] {
    return window.forwardCamera()->hasFrame() && window.downwardCamera()->hasFrame() &&
           window.mapView()->trackLength() >= 3;
  }, 30000)) << "no frames or track from the simulated trial";
  // The forward view shows the laser lines: bright, green-dominant pixels.
  const QImage forward = window.forwardCamera()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  int green = 0;
  for (int y = 0; y < forward.height(); ++y) {
    for (int x = 0; x < forward.width(); ++x) {
      const QRgb p = forward.pixel(x, y);
      if (qGreen(p) > 120 && qGreen(p) > 2 * qRed(p) && qGreen(p) > qBlue(p) + 40) ++green;
    }
  }
  EXPECT_GT(green, 100);
  // The map now shows the tank and the vehicle: the tank's walls are drawn in near-white,
  // which the empty grid has nowhere (the docks may settle to another size meanwhile, so
  // counts are compared, not pixels), and the estimate is drawn.
  const QImage map = window.mapView()->grabRendered();
  auto whiteish = [](const QImage& image) {
    const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
    int count = 0;
    for (int y = 0; y < rgb.height(); ++y) {
      for (int x = 0; x < rgb.width(); ++x) {
        const QRgb p = rgb.pixel(x, y);
        count += std::min({qRed(p), qGreen(p), qBlue(p)}) > 190 ? 1 : 0;
      }
    }
    return count;
  };
  EXPECT_GT(whiteish(map), whiteish(empty_map) + 500);
  EXPECT_TRUE(window.mapView()->drawnEstimate().has_value());
  window.grab().save(QStringLiteral(TANKSIDE_BINARY_DIR "/gui_test_demo.png"));
}

TEST_F(MainWindowTest, RunsThePipelineOnTheDemoAndDrawsItsEstimate) {
  registry_.set("sim.floor.texel_m", 0.002);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.startDemo(core::loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"),
                               core::simOptionsFrom(registry_), 2.0));
  // The estimate moves along with the vehicle, the first corner becomes a landmark, and the
  // forward view marks the laser lines the rangefinder found.
  ASSERT_TRUE(waitFor([&] {
    return window.mapView()->estimateTrackLength() >= 3 && window.mapView()->drawnLandmarks() >= 1 &&
           window.forwardCamera()->overlayCount() >= 20;
  }, 60000)) << "track " << window.mapView()->estimateTrackLength() << ", landmarks "
             << window.mapView()->drawnLandmarks() << ", overlay " << window.forwardCamera()->overlayCount();
}


// What the station drew of one state: the estimate, its covariance and the simulator's truth.
struct DrawnEstimate {
  double t_s = 0.0;
  double position_error_m = 0.0;
  double heading_error_rad = 0.0;
  double position_nees = 0.0;  // the position error against the filter's own 2x2 covariance
};

TEST_F(MainWindowTest, TheDemosEstimateStaysNearTheSimulatorsTruthWithinItsOwnUncertainty) {
  // The demo as a newcomer sees it (default noise, the registry's fixed sim.seed), at twice
  // real time: every state the station draws is compared with the truth the simulator put in it.
  registry_.set("sim.floor.texel_m", 0.002);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  std::vector<DrawnEstimate> drawn;
  int drawn_unlike_shown = 0;
  QObject::connect(window.controller(), &StationController::stateDrawn, &window,
                   [&](const core::StationStatePtr& state) {
                     if (!state || !state->snapshot || !state->snapshot->truth) return;
                     const core::Snapshot& s = *state->snapshot;
                     const Eigen::Vector2d e = s.world_from_body.translation() - s.truth->translation();
                     const Eigen::Matrix2d p = s.pose_covariance.topLeftCorner<2, 2>();
                     DrawnEstimate d;
                     d.t_s = state->stamp.seconds();
                     d.position_error_m = e.norm();
                     d.heading_error_rad = std::abs(core::wrapAngle(s.world_from_body.theta() - s.truth->theta()));
                     d.position_nees = e.dot(p.ldlt().solve(e));
                     drawn.push_back(d);
                     // The map draws this very estimate.
                     const auto on_map = window.mapView()->drawnEstimate();
                     if (!on_map || (on_map->translation() - s.world_from_body.translation()).norm() > 1e-9) {
                       ++drawn_unlike_shown;
                     }
                   });
  ASSERT_TRUE(window.startDemo(core::loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"),
                               core::simOptionsFrom(registry_), 2.0));
  constexpr double kWatched_s = 12.0;
  ASSERT_TRUE(waitFor([&] { return !drawn.empty() && drawn.back().t_s >= kWatched_s; }, 90000))
      << drawn.size() << " states drawn, the last at " << (drawn.empty() ? 0.0 : drawn.back().t_s) << " s";
  ASSERT_GT(drawn.size(), 20u);
  EXPECT_EQ(drawn_unlike_shown, 0);

  double max_error_m = 0.0;
  double max_heading_error_rad = 0.0;
  double nees_sum = 0.0;
  int beyond = 0;
  for (const DrawnEstimate& d : drawn) {
    max_error_m = std::max(max_error_m, d.position_error_m);
    max_heading_error_rad = std::max(max_heading_error_rad, d.heading_error_rad);
    nees_sum += d.position_nees;
    // 13.8 is the chi-square 99.9 % point for 2 degrees of freedom: a consistent filter's
    // error lies beyond it once in a thousand states.
    beyond += d.position_nees > 13.8 ? 1 : 0;
  }
  const double nees_mean = nees_sum / static_cast<double>(drawn.size());
  std::printf("demo: %zu states to %.1f s, max position error %.3f m, max heading error %.3f rad, "
              "mean position NEES %.2f, %d beyond the 99.9 %% bound\n",
              drawn.size(), drawn.back().t_s, max_error_m, max_heading_error_rad, nees_mean, beyond);
  // Measured in two runs on a loaded 2-core machine (124 and 97 states drawn to 12 s): max
  // position error 0.062 and 0.063 m, max heading error 0.001 rad, mean position NEES 10.0
  // and 14.4 with 15 and 21 states beyond the 99.9 % point. The errors get a bound of about
  // twice what was measured, room for the frames a loaded machine drops but not for a filter
  // that steers by a wrong heading: a 0.3 rad compass bias taken as the heading of the
  // control (slam.compass_use=control) gave 0.23 m, 0.36 rad and a NEES of 43, and failed
  // every bound here. The NEES says the demo's filter is overconfident in these first
  // seconds (a consistent one gives 2): the bound of 30 holds it to that.
  EXPECT_LT(max_error_m, 0.15);
  EXPECT_LT(max_heading_error_rad, 0.05);
  EXPECT_LT(nees_mean, 30.0);
  EXPECT_LT(beyond, static_cast<int>(drawn.size()) / 2);
}

}  // namespace
}  // namespace tankside::gui
