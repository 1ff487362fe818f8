// The review pieces of the station: plots on the time cursor, map layers, the VO overlay,
// PNG export at a chosen resolution, bookmarks beside a log.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <QTemporaryDir>
#include <gtest/gtest.h>

#include "camera_view.h"
#include "gui_test_support.h"
#include "map_view.h"
#include "plot_panel.h"
#include "plot_view.h"
#include "review_controller.h"
#include "station_controller.h"
#include "timeline.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/review/mission_report.h"
#include "vo_overlay.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

core::ReviewData sampleData() {
  core::ReviewData data;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    data.truth.push_back({t, core::Pose2(0.1 * t, 0.0, 0.0)});
    core::TrajectoryRow row{t, core::Pose2(0.1 * t, 0.02 * std::sin(t), 0.01), Eigen::Matrix3d::Identity() * 1e-3};
    if (data.tracks.empty()) data.tracks.push_back({"ekf", {}});
    data.tracks[0].rows.push_back(row);
  }
  return data;
}

// Columns where the cursor's red is the majority colour of the middle rows.
double redColumn(const QImage& image) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  double sum = 0.0;
  int count = 0;
  for (int x = 0; x < rgb.width(); ++x) {
    int red = 0;
    for (int y = rgb.height() / 3; y < 2 * rgb.height() / 3; ++y) {
      const QRgb p = rgb.pixel(x, y);
      if (qRed(p) > 180 && qGreen(p) < 80 && qBlue(p) < 80) ++red;
    }
    if (red > rgb.height() / 6) {
      sum += x;
      ++count;
    }
  }
  return count > 0 ? sum / count : -1.0;
}

int pixelsNear(const QImage& image, QColor colour, int tolerance = 40) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  int n = 0;
  for (int y = 0; y < rgb.height(); ++y) {
    for (int x = 0; x < rgb.width(); ++x) {
      const QRgb p = rgb.pixel(x, y);
      if (std::abs(qRed(p) - colour.red()) + std::abs(qGreen(p) - colour.green()) +
              std::abs(qBlue(p) - colour.blue()) < tolerance) {
        ++n;
      }
    }
  }
  return n;
}

TEST(PlotView, TheCursorMovesAcrossAFixedRangeAndIsFollowed) {
  PlotView view;
  view.resize(800, 300);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.setPlot(core::positionErrorPlot(sampleData()));
  EXPECT_EQ(view.drawnSeries(), 2u);  // the error and its 2-sigma bound
  view.setFollowCursor(false);
  view.setVisibleTimeRange(0.0, 20.0);
  view.setCursorTime(5.0);
  const double x5 = redColumn(view.renderImage(800));
  view.setCursorTime(15.0);
  const double x15 = redColumn(view.renderImage(800));
  ASSERT_GT(x5, 0.0);
  ASSERT_GT(x15, 0.0);
  // Ten seconds of a 20 s axis: about half the plot area's width (the axes take some room).
  EXPECT_GT(x15 - x5, 0.35 * 800);
  EXPECT_LT(x15 - x5, 0.5 * 800);

  // Not following: the range stays where the user put it.
  view.setVisibleTimeRange(0.0, 4.0);
  view.setCursorTime(10.0);
  EXPECT_DOUBLE_EQ(view.visibleTimeRange().first, 0.0);
  // Following: the range moves to the cursor and keeps its width.
  view.setFollowCursor(true);
  const auto [t0, t1] = view.visibleTimeRange();
  EXPECT_LE(t0, 10.0);
  EXPECT_GE(t1, 10.0);
  EXPECT_NEAR(t1 - t0, 4.0, 1e-9);
}

TEST(PlotView, ManyEstimatesLeaveTheirBoundsOutOfTheLegendAndTheTitleSaysWhatDashedIs) {
  PlotView view;
  view.resize(640, 240);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  core::ReviewData data = sampleData();
  view.setPlot(core::positionErrorPlot(data));
  // One estimate: the error and its bound, both named.
  EXPECT_EQ(view.legendLabels(), (std::vector<std::string>{"ekf", "ekf 2-sigma"}));
  EXPECT_EQ(view.title(), "Position error against truth");
  // Four (as the Compare dock draws them: the station's two and runs A and B): eight lines,
  // and a legend of eight would be cut off at the dock's height.
  for (const char* filter : {"deadreckon", "A:ekf", "B:fastslam"}) {
    data.tracks.push_back({filter, data.tracks[0].rows});
  }
  view.setPlot(core::positionErrorPlot(data));
  EXPECT_EQ(view.drawnSeries(), 8u);
  EXPECT_EQ(view.legendLabels(), (std::vector<std::string>{"ekf", "deadreckon", "A:ekf", "B:fastslam"}));
  EXPECT_EQ(view.title(), "Position error against truth (dashed: 2-sigma bounds)");
  // The NEES band is shared by all the estimates: it stays in the legend.
  view.setPlot(core::neesPlot(data));
  const std::vector<std::string>& labels = view.legendLabels();
  EXPECT_EQ(labels.size(), 6u);
  EXPECT_NE(std::find(labels.begin(), labels.end(), "chi-square 95% upper"), labels.end());
}

TEST(PlotView, RendersAtTheChosenWidthWithTheFiltersColour) {
  PlotView view;
  view.resize(640, 240);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.setPlot(core::positionErrorPlot(sampleData()));
  const QImage image = view.renderImage(1600);
  EXPECT_EQ(image.width(), 1600);
  EXPECT_EQ(image.height(), 600);
  // The ekf line in its track colour, at this resolution.
  EXPECT_GT(pixelsNear(image, QColor(QString::fromStdString(core::trackColour("ekf")))), 400);
}

TEST(PlotPanel, VisiblePlotsAreClippedToEachViewsRange) {
  PlotPanel panel;
  panel.resize(800, 320);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  panel.setPlots(core::reviewPlots(sampleData()));
  EXPECT_EQ(panel.plotCount(), 5u);
  panel.view("position_error")->setFollowCursor(false);
  panel.view("position_error")->setVisibleTimeRange(2.0, 3.0);
  const auto visible = panel.visiblePlots();
  ASSERT_EQ(visible.size(), 5u);
  const core::TimeSeries& ekf = visible[0].series[0];
  ASSERT_FALSE(ekf.t_s.empty());
  EXPECT_GE(ekf.t_s.front(), 2.0);
  EXPECT_LE(ekf.t_s.back(), 3.0);
  EXPECT_EQ(ekf.t_s.size(), 11u);  // 2.0, 2.1, ..., 3.0 (to rounding at the ends)
  panel.setCursorTime(7.5);
  EXPECT_EQ(panel.view("nees")->cursorTime(), 7.5);
}

TEST(MapViewLayers, AnOverconfidentFilterIsSaidToBeSoAndItsEllipseStandsOut) {
  MapView map;
  map.resize(700, 500);
  map.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&map));
  core::Snapshot s;
  s.filter = "fastslam";
  s.world_from_body = core::Pose2(1.0, 1.0, 0.0);
  s.pose_covariance = Eigen::Matrix3d::Identity() * 0.04;  // a 0.4 m 2-sigma circle
  s.particles = {{core::Pose2(1, 1, 0), 1.0}, {core::Pose2(1.1, 1, 0), 1.0}};
  s.consistency.state = "consistent";
  s.consistency.nis_ratio = 1.1;
  s.consistency.upper_ratio = 1.9;
  map.setEstimate(s);
  map.fitView();
  EXPECT_EQ(map.drawnConsistencyNote(), "");
  const QColor warning(255, 46, 46);  // the warning colour, as drawn
  const int calm = pixelsNear(map.renderImage(700), warning);

  s.consistency.state = "overconfident";
  s.consistency.nis_ratio = 4.31;
  s.consistency.recoveries = 2;
  map.setEstimate(s);
  const std::string note = map.drawnConsistencyNote();
  EXPECT_EQ(note,
            "FastSLAM overconfident\ninnovations 4.3x what its uncertainty explains (bound 1.9x)\n"
            "the ellipses and the cloud understate its error, widened 2 times to recover");
  EXPECT_GT(pixelsNear(map.renderImage(700), warning), calm + 100);  // the ellipse and the note

  s.consistency.state = "pessimistic";
  s.consistency.nis_ratio = 0.31;
  s.filter = "ekf";
  s.particles.clear();
  map.setEstimate(s);
  EXPECT_EQ(map.drawnConsistencyNote(), "");  // it misleads no one into trusting it
  map.clearEstimate();
  EXPECT_EQ(map.drawnConsistencyNote(), "");
}

TEST(MapViewLayers, ScanCornersLinksAndWeightedParticles) {
  MapView map;
  map.resize(600, 500);
  map.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&map));
  core::Snapshot s;
  s.world_from_body = core::Pose2(1.0, 1.0, 0.0);
  s.scan.max_range_m = 5.0;
  for (int i = 0; i < 5; ++i) s.scan.readings.push_back({-0.2 + 0.1 * i, 1.5, 0.01, i != 2});
  s.lines.push_back({{1.5, -0.5}, {1.5, 0.5}, 12});
  core::CornerFeature corner;
  corner.position_m = {1.5, 0.5};
  corner.associated_landmark = 4;
  s.corners.push_back(corner);
  core::CornerFeature fresh;
  fresh.position_m = {1.5, -0.5};
  s.corners.push_back(fresh);
  core::LandmarkEstimate landmark;
  landmark.id = 4;
  landmark.position_m = {2.55, 1.45};
  landmark.covariance_m2 = Eigen::Matrix2d::Identity() * 1e-3;
  s.landmarks.push_back(landmark);
  s.particles = {{core::Pose2(1, 1, 0), 1.0}, {core::Pose2(1.1, 1, 0), 1.0}, {core::Pose2(1, 1.1, 0), 2.0}};
  map.setEstimate(s);
  map.setCurrentStep(s);
  EXPECT_EQ(map.drawnScanPoints(), 4u);
  EXPECT_EQ(map.drawnScanLines(), 1u);
  EXPECT_EQ(map.drawnCorners(), 2u);
  EXPECT_EQ(map.drawnAssociations(), 1u);  // only the associated corner is linked
  EXPECT_EQ(map.drawnParticles(), 3u);
  EXPECT_NEAR(map.drawnEffectiveSampleSize(), 1.0 / (0.0625 + 0.0625 + 0.25), 1e-9);

  map.setReferenceTracks({{"deadreckon", QColor(230, 159, 0), {{0, 0}, {1, 0}, {1, 1}}}});  // any colour
  EXPECT_EQ(map.drawnReferenceTracks(), 1u);
  map.fitView();
  const QImage image = map.renderImage(1200);
  EXPECT_EQ(image.width(), 1200);
  EXPECT_EQ(image.height(), 1000);
  EXPECT_GT(pixelsNear(image, QColor(230, 159, 0)), 50);  // the dead-reckoning track drawn

  // Where the step reports its pairings, they are the links: one per paired observation.
  s.links = {{1.0, 0.0, 4}, {1.2, 0.3, -1}, {0.9, -0.2, 4}};
  map.setCurrentStep(s);
  EXPECT_EQ(map.drawnAssociations(), 2u);

  map.clearCurrentStep();
  EXPECT_EQ(map.drawnScanPoints(), 0u);
  EXPECT_EQ(map.drawnAssociations(), 0u);
}

TEST(VoOverlay, TemplateAndMatchOnTheDownwardPicture) {
  core::VoFrameResult result;
  result.has_reference = true;
  result.shift.template_left_px = 100;
  result.shift.template_top_px = 80;
  result.shift.template_width_px = 200;
  result.shift.template_height_px = 160;
  result.shift.du_px = 12.5;
  result.shift.dv_px = -4.0;
  result.shift.score = 0.934;
  result.shift.valid = true;
  const VoOverlay overlay = voOverlayFrom(result);
  ASSERT_EQ(overlay.rects.size(), 2u);
  EXPECT_TRUE(overlay.rects[0].dashed);
  EXPECT_EQ(overlay.rects[1].image_px, QRectF(112.5, 76.0, 200, 160));
  EXPECT_TRUE(overlay.caption.contains("0.934")) << overlay.caption.toStdString();

  result.shift.valid = false;
  result.shift.reason = "too little texture";
  EXPECT_TRUE(voOverlayFrom(result).caption.contains("refused: too little texture"));
  EXPECT_TRUE(voOverlayFrom(core::VoFrameResult{}).rects.empty());

  CameraView view("Downward camera");
  QImage frame(640, 480, QImage::Format_RGB32);
  frame.fill(QColor(90, 80, 70));
  view.setFrame(frame, core::Stamp::fromSeconds(1.0));
  result.shift.valid = true;
  const VoOverlay drawn = voOverlayFrom(result);
  view.setOverlayRects(drawn.rects, drawn.caption);
  const QImage image = view.renderImage(1280);
  EXPECT_EQ(image.size(), QSize(1280, 960));
  // The match's green outline, about 2 x (200 + 160) picture pixels long, doubled by the scale.
  EXPECT_GT(pixelsNear(image, QColor(90, 255, 120)), 1000);
}

TEST(ReviewController, BookmarksOfTheLogAndBesideItAreOnTheTimelineAndTheLogIsNeverChanged) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  // A mission log that records an operator's bookmark itself (/station/bookmark).
  const std::string log = dir.filePath("trial.mcap").toStdString();
  {
    core::log::MissionRecorder recorder(log, {});
    recorder.recordBookmark(core::Stamp::fromSeconds(3.25), "recorded", "marked while diving");
    recorder.close();
  }
  const std::string original = slurp(log);
  ASSERT_FALSE(original.empty());
  core::ParameterRegistry registry;
  core::Logger logger;
  core::defineCoreParameters(registry);
  StationController station(registry, logger, StationViews{});
  MapView map;
  PlotPanel plots;
  CameraView downward("Downward camera");
  Timeline timeline;
  const ReviewViews views{&map, nullptr, &downward, &plots, &timeline};
  {
    ReviewController review(registry, station, views);
    EXPECT_EQ(review.setSource("trial.mcap", log), "");
    ASSERT_EQ(review.logBookmarks().size(), 1u);
    EXPECT_EQ(review.logBookmarks()[0].label, "recorded");
    EXPECT_DOUBLE_EQ(review.logBookmarks()[0].t_s, 3.25);
    review.addBookmark({4.0, "second", ""});
    review.addBookmark({1.5, "first", "the laser sees the corner"});
    ASSERT_EQ(timeline.bookmarks().size(), 3u);
  }
  timeline.setBookmarks({});
  ReviewController reopened(registry, station, views);
  EXPECT_EQ(reopened.setSource("trial.mcap", log), "");
  ASSERT_EQ(reopened.bookmarks().size(), 2u);
  EXPECT_EQ(reopened.bookmarks()[0].label, "first");
  EXPECT_EQ(reopened.bookmarks()[0].note, "the laser sees the corner");
  // All three on the timeline at the opening, in time order.
  ASSERT_EQ(timeline.bookmarks().size(), 3u);
  EXPECT_EQ(timeline.bookmarks()[0].label, "first");
  EXPECT_EQ(timeline.bookmarks()[1].label, "recorded");
  EXPECT_EQ(timeline.bookmarks()[1].time, core::Stamp::fromSeconds(3.25));
  EXPECT_EQ(timeline.bookmarks()[2].label, "second");
  // The log is byte for byte what it was; the sidecar is beside it.
  EXPECT_EQ(slurp(log), original);
  EXPECT_TRUE(std::filesystem::exists(core::bookmarkSidecarPath(log)));
  // And all of them in the report.
  const std::string html = core::renderMissionReportHtml(reopened.report());
  EXPECT_NE(html.find("the laser sees the corner"), std::string::npos);
  EXPECT_NE(html.find("marked while diving"), std::string::npos);

  // A damaged sidecar is said, and the log's own bookmarks still show.
  std::ofstream(core::bookmarkSidecarPath(log)) << "{ not json";
  const std::string why = reopened.setSource("trial.mcap", log);
  EXPECT_NE(why.find("bookmarks.json"), std::string::npos) << why;
  EXPECT_EQ(timeline.bookmarks().size(), 1u);
}

}  // namespace
}  // namespace tankside::gui
