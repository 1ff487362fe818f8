// Text over the station's views reads: times as seconds since the session's start to the
// millisecond, overlay labels that never cover each other or leave the picture, refusal
// reasons broken into lines instead of cut off (the frozen laser frame's depth labels:
// tuning_test.cpp).
#include <optional>
#include <vector>

#include <QFontMetricsF>
#include <QTreeWidget>
#include <QTreeWidgetItem>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "camera_view.h"
#include "gui_test_support.h"
#include "image_conversion.h"
#include "parameter_panel.h"
#include "text_layout.h"
#include "time_text.h"
#include "timeline.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "vo_overlay.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

// A live vehicle's clock: seconds since 1970, as the link stamps its events.
constexpr std::int64_t kWallClockStart_ns = 1'797'000'000'000'000'000;

bool overlap(const QRectF& a, const QRectF& b) {
  const QRectF common = a.intersected(b);
  return common.width() > 0.0 && common.height() > 0.0;
}

TEST(TimeText, SecondsSinceTheOriginToTheMillisecond) {
  EXPECT_EQ(timeText(core::Stamp::fromNanoseconds(12'345'678'901)), "12.346 s");
  EXPECT_EQ(timeText(core::Stamp::fromNanoseconds(2'500'000'000)), "2.500 s");
  EXPECT_EQ(timeText(core::Stamp()), "0.000 s");
  const core::Stamp origin = core::Stamp::fromNanoseconds(kWallClockStart_ns);
  EXPECT_EQ(timeText(origin + 3'250'000'000, origin), "3.250 s");
  EXPECT_EQ(timeText(origin + 3'600'000'400'000, origin), "3600.000 s");
  EXPECT_EQ(timeText(origin + (-1'500'000), origin), "-0.002 s");
  EXPECT_EQ(timeText(origin + (-400'000), origin), "0.000 s");
}

TEST(CameraViewCaption, ShowsMillisecondsSinceTheSessionStartNotTheVehiclesClock) {
  CameraView view("Forward camera");
  view.resize(320, 240);
  const core::Stamp origin = core::Stamp::fromNanoseconds(kWallClockStart_ns);
  view.setFrame(toQImage(cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 40, 40))), origin + 12'345'678'901);
  view.setOverlay({}, origin + 12'312'345'678);
  view.setTimeOrigin(origin);
  EXPECT_EQ(view.captionText(), "Forward camera  t = 12.346 s  overlay t = 12.312 s");
  // What the view records and compares stays the vehicle's own stamp.
  EXPECT_EQ(view.frameStamp(), origin + 12'345'678'901);
}

TEST(TimelineText, CountsFromTheSessionStartLikeTheCaptions) {
  Timeline timeline;
  const core::Stamp origin = core::Stamp::fromNanoseconds(kWallClockStart_ns);
  timeline.setSpan(origin, origin + 10'000'000'000);
  timeline.setCursor(origin + 3'250'000'000);
  timeline.setTimeOrigin(origin);
  EXPECT_EQ(timeline.timeLabelText(), "3.250 s / 10.000 s");
  timeline.setCursor(origin + 4'000'400'000);
  EXPECT_EQ(timeline.timeLabelText(), "4.000 s / 10.000 s");
  EXPECT_EQ(timeline.cursor(), origin + 4'000'400'000);
}

core::VoFrameResult voMatch(double du_px, double dv_px) {
  core::VoFrameResult result;
  result.has_reference = true;
  result.shift.template_left_px = 100;
  result.shift.template_top_px = 80;
  result.shift.template_width_px = 120;
  result.shift.template_height_px = 90;
  result.shift.du_px = du_px;
  result.shift.dv_px = dv_px;
  result.shift.score = 0.95;
  result.shift.valid = true;
  return result;
}

TEST(CameraViewLabels, TheVoTemplateAndMatchLabelsNeverOverlapAndStayInThePicture) {
  CameraView view("Downward camera");
  view.setFrame(toQImage(cv::Mat(240, 320, CV_8UC1, cv::Scalar(90))), core::Stamp::fromSeconds(1.0));
  for (const QSize canvas : {QSize(320, 240), QSize(640, 480), QSize(200, 150), QSize(480, 200)}) {
    // The picture in that canvas (fitted, aspect kept, centred).
    const QSize fitted = QSize(320, 240).scaled(canvas, Qt::KeepAspectRatio);
    const QRectF picture(QPointF((canvas.width() - fitted.width()) / 2, (canvas.height() - fitted.height()) / 2),
                         QSizeF(fitted));
    for (const auto& [du, dv] : std::vector<std::pair<double, double>>{
             {0.0, 0.0}, {1.1, 0.9}, {-2.0, 3.0}, {6.0, -4.0}, {30.0, 0.0}, {0.0, 12.0}, {-60.0, -50.0}}) {
      const VoOverlay overlay = voOverlayFrom(voMatch(du, dv));
      view.setOverlayRects(overlay.rects, overlay.caption);
      const std::vector<std::optional<QRectF>> labels = view.overlayLabelRects(canvas);
      ASSERT_EQ(labels.size(), 2u);
      ASSERT_TRUE(labels[0] && labels[1]) << "a label found no room at " << du << ", " << dv << " in "
                                          << canvas.width() << "x" << canvas.height();
      EXPECT_FALSE(overlap(*labels[0], *labels[1])) << du << ", " << dv;
      EXPECT_TRUE(picture.contains(*labels[0]) && picture.contains(*labels[1])) << du << ", " << dv;
    }
  }
  // Without labels or a picture there is nothing to place.
  view.setOverlayRects({{QRectF(10, 10, 20, 20), Qt::red, false, {}}});
  EXPECT_FALSE(view.overlayLabelRects(QSize(320, 240)).front().has_value());
}

TEST(LabelPlacement, TakesTheFirstFreePlaceAndLeavesOutWhatFitsNowhere) {
  const QRectF bounds(0, 0, 100, 50);
  const std::vector<std::optional<QRectF>> placed = placeLabels(
      {{{QRectF(10, 10, 30, 10)}},
       {{QRectF(20, 10, 30, 10), QRectF(20, 20, 30, 10)}},         // the first place is taken
       {{QRectF(90, 10, 30, 10), QRectF(15, 15, 30, 10)}},         // outside, then overlapping both
       {{QRectF(40, 10, 30, 10)}}},                                 // touches the first: allowed
      bounds);
  ASSERT_EQ(placed.size(), 4u);
  EXPECT_EQ(placed[0], QRectF(10, 10, 30, 10));
  EXPECT_EQ(placed[1], QRectF(20, 20, 30, 10));
  EXPECT_FALSE(placed[2].has_value());
  EXPECT_EQ(placed[3], QRectF(40, 10, 30, 10));
}

TEST(TextWrap, BreaksAtSpacesWithinTheWidthAndDropsNothing) {
  QFont font;
  const QFontMetricsF metrics(font);
  const QString text = QStringLiteral(
      "fastslam.new_landmark_probability (0.5) must be at least fastslam.gate_probability (0.99999); the "
      "filter keeps its previous settings at the next restart");
  for (const double width : {80.0, 150.0, 300.0, 2000.0}) {
    const QStringList lines = wrapText(text, metrics, width);
    for (const QString& line : lines) EXPECT_LE(metrics.horizontalAdvance(line), width) << line.toStdString();
    if (width >= 300.0) {
      EXPECT_EQ(lines.join(' '), text);  // every word fits a line: broken at spaces only
    }
    QString rejoined = lines.join(QString());
    rejoined.remove(' ');
    QString all = text;
    all.remove(' ');
    EXPECT_EQ(rejoined, all) << width;
  }
  EXPECT_EQ(wrapText(text, metrics, 2000.0).size(), 1);
}

TEST(ParameterPanelReason, ALongRefusalIsWrappedToThePanelAndReadsWhole) {
  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  ParameterPanel panel(registry);
  panel.resize(340, 600);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  const std::string why =
      "fastslam.new_landmark_probability (0.5) must be at least fastslam.gate_probability (0.99999): a "
      "sighting that no landmark explains would otherwise be dropped; the filter keeps its previous settings "
      "at the next restart";
  panel.showPipelineRefusals({{"fastslam.gate_probability", why}});
  EXPECT_EQ(panel.refusalShown("fastslam.gate_probability").toStdString(), why);
  for (const int width : {340, 560, 400}) {
    panel.resize(width, 600);
    ASSERT_TRUE(waitFor([&] { return panel.width() == width; }));
    QTest::qWait(20);
    QTreeWidgetItem* row = panel.refusalRowFor("fastslam.gate_probability");
    ASSERT_NE(row, nullptr);
    const QStringList lines = row->text(0).split('\n');
    EXPECT_GT(lines.size(), 1) << "the reason is wider than the panel: it must take several lines";
    const QFontMetricsF metrics(row->treeWidget()->font());
    for (const QString& line : lines) {
      EXPECT_LE(metrics.horizontalAdvance(line), panel.reasonWidthPx()) << width << ": " << line.toStdString();
    }
    EXPECT_EQ(lines.join(' ').toStdString(), why);
    // The row is as tall as its lines, so none is cut off.
    const QRect shown = row->treeWidget()->visualItemRect(row);
    EXPECT_GE(shown.height(), static_cast<int>(lines.size() * metrics.lineSpacing())) << width;
  }
}

}  // namespace
}  // namespace tankside::gui
