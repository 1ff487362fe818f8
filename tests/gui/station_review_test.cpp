// The review parts in the running station: on the demo, the plots follow the cursor (the time
// of the state drawn), the downward view shows the VO match, the map the dead-reckoning track
// and the current scan, and a PNG and a mission report exported from the window hold what
// the window shows.
#include <cmath>
#include <fstream>
#include <sstream>

#include <QTemporaryDir>
#include <gtest/gtest.h>

#include "camera_view.h"
#include "gui_test_support.h"
#include "main_window.h"
#include "map_view.h"
#include "plot_panel.h"
#include "plot_view.h"
#include "review_controller.h"
#include "station_parameters.h"
#include "tankside/core/params/core_parameters.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/sim/trial_player.h"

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

TEST(StationReview, PlotsFollowTheCursorAndExportsHoldWhatIsShown) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  core::ParameterRegistry registry;
  core::Logger logger;
  core::defineCoreParameters(registry);
  defineStationParameters(registry);
  registry.set("sim.floor.texel_m", 0.002);
  auto player = std::make_unique<core::TrialPlayer>(
      core::loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"),
      core::simOptionsFrom(registry));
  MainWindow window(registry, logger, dir.filePath("layout.ini"));
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  EXPECT_EQ(window.plotPanel()->plotCount(), 5u);  // the tabs are there before any data
  window.startDemo(std::move(player));

  ReviewController* review = window.review();
  ASSERT_TRUE(waitFor([&] {
    const auto* track = review->recorder().estimateTrack();
    return track != nullptr && track->rows.size() >= 8 && !review->recorder().data().vo.empty() &&
           !review->recorder().data().laser.empty();
  }, 120000)) << "states recorded: "
              << (review->recorder().estimateTrack() ? review->recorder().estimateTrack()->rows.size() : 0)
              << ", VO " << review->recorder().data().vo.size() << ", laser " << review->recorder().data().laser.size();
  window.review()->refreshPlots();
  QTest::qWait(100);

  // The plots' cursor is the time of the state drawn.
  const double drawn_t_s = review->lastState()->stamp.seconds();
  for (const char* key : {"position_error", "nees", "laser_range", "vo_score"}) {
    PlotView* view = window.plotPanel()->view(key);
    ASSERT_NE(view, nullptr) << key;
    ASSERT_TRUE(view->cursorTime()) << key;
    EXPECT_NEAR(*view->cursorTime(), drawn_t_s, 0.5) << key;  // a state or two may arrive in between
    const auto [t0, t1] = view->visibleTimeRange();
    EXPECT_LE(t0, *view->cursorTime()) << key;
    EXPECT_GE(t1, *view->cursorTime()) << key;
  }
  EXPECT_GT(window.plotPanel()->view("position_error")->drawnSeries(), 2u);  // ekf and dead reckoning

  // The views: the VO's template and match, the dead-reckoning track, the current scan.
  EXPECT_EQ(window.downwardCamera()->overlayRects().size(), 2u);
  EXPECT_TRUE(window.downwardCamera()->overlayCaption().contains("VO score"));
  EXPECT_EQ(window.mapView()->drawnReferenceTracks(), 1u);
  EXPECT_GT(window.mapView()->drawnScanPoints(), 10u);

  // PNG of the map at twice the window's width, and of a plot.
  const QString map_png = dir.filePath("map.png");
  window.exportViewPng("map", 2 * window.mapView()->width(), map_png);
  QImage map;
  ASSERT_TRUE(map.load(map_png));
  EXPECT_EQ(map.width(), 2 * window.mapView()->width());
  EXPECT_NEAR(static_cast<double>(map.height()) / map.width(),
              static_cast<double>(window.mapView()->height()) / window.mapView()->width(), 0.01);
  EXPECT_GT(testing::fractionUnlike(map, QColor::fromRgbF(0.07, 0.09, 0.13)), 0.02);  // more than background
  const QString plot_png = dir.filePath("plot.png");
  window.exportViewPng("position_error", 1000, plot_png);
  QImage plot;
  ASSERT_TRUE(plot.load(plot_png));
  EXPECT_EQ(plot.width(), 1000);
  EXPECT_THROW(window.exportViewPng("periscope", 100, dir.filePath("x.png")), std::runtime_error);

  // The report: the metrics of what was recorded, the tracks drawn point for point.
  const QString report_path = dir.filePath("report.html");
  window.review()->exportReport(report_path.toStdString());
  const std::string html = slurp(report_path);
  const core::ReviewData data = review->recorder().data();
  const core::FilterTrack* ekf = nullptr;
  for (const auto& t : data.tracks) {
    if (t.filter == "ekf") ekf = &t;
  }
  ASSERT_NE(ekf, nullptr);
  EXPECT_GE(pointCount(html, "data-track=\"ekf\""), ekf->rows.size());  // more may have arrived since
  EXPECT_GE(pointCount(html, "data-track=\"deadreckon\""), 8u);
  EXPECT_GE(pointCount(html, "data-track=\"truth\""), 8u);
  EXPECT_NE(html.find("data-filter=\"ekf\" data-metric=\"ate_rmse_m\" data-value=\""), std::string::npos);
  EXPECT_EQ(html.find("data-filter=\"ekf\" data-metric=\"ate_rmse_m\" data-value=\"null\""), std::string::npos);
  EXPECT_NE(html.find("<code>laser.segments</code>"), std::string::npos);
  EXPECT_NE(html.find("data-series=\"ekf 2-sigma\""), std::string::npos);
  EXPECT_NE(html.find("class=\"outline\""), std::string::npos);  // the tank's walls

  // The plots' visible data as CSV.
  const QString csv_path = dir.filePath("plots.csv");
  window.review()->exportPlotCsv(csv_path.toStdString());
  const std::string csv = slurp(csv_path);
  EXPECT_EQ(csv.rfind("plot,series,t_s,value\n", 0), 0u);
  const auto [v0, v1] = window.plotPanel()->view("position_error")->visibleTimeRange();
  EXPECT_NE(csv.find("\nposition_error,ekf,"), std::string::npos)
      << "visible " << v0 << ".." << v1 << ", cursor " << drawn_t_s << "\n" << csv.substr(0, 400);
  EXPECT_NE(csv.find("\nvo_score,used,"), std::string::npos);
}

}  // namespace
}  // namespace tankside::gui
