// Tuning in the station: the parameter panel's search, changed-value highlight, resets,
// presets and refusals at the field; the pipeline's refusals shown where the edit was made
// while other modules' live edits keep working; the frozen forward frame re-run at every
// `laser.*` edit.
#include <algorithm>
#include <cstdio>

#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QFile>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTreeWidgetItem>
#include <gtest/gtest.h>

#include "../core/laser/rendered_laser_frame.h"
#include "frozen_laser_view.h"
#include "frozen_vo_view.h"
#include "gui_test_support.h"
#include "log_panel.h"
#include "main_window.h"
#include "parameter_panel.h"
#include "station_controller.h"
#include "station_parameters.h"
#include "station_window_test.h"
#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/vo/prepared_frame.h"
#include "tankside/core/vo/vo_parameters.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace tankside::gui {
namespace {

using testing::waitFor;

void typeInto(ParameterPanel& panel, const std::string& name, const QString& text) {
  auto* line = qobject_cast<QLineEdit*>(panel.editorFor(name));
  ASSERT_NE(line, nullptr) << name;
  line->setText(text);
  emit line->editingFinished();
}

class TuningPanelTest : public ::testing::Test {
 protected:
  void SetUp() override { core::defineCoreParameters(registry_); }
  core::ParameterRegistry registry_;
};

TEST_F(TuningPanelTest, ChangedValuesAreHighlightedAndResetOneOrAGroup) {
  ParameterPanel panel(registry_);
  EXPECT_FALSE(panel.highlightedAsChanged("laser.threshold"));
  typeInto(panel, "laser.threshold", "55");
  typeInto(panel, "laser.segments", "31");
  typeInto(panel, "vo.min_score", "0.3");
  EXPECT_DOUBLE_EQ(registry_.real("laser.threshold"), 55.0);
  EXPECT_TRUE(panel.highlightedAsChanged("laser.threshold"));
  EXPECT_TRUE(panel.highlightedAsChanged("laser.segments"));
  EXPECT_FALSE(panel.highlightedAsChanged("laser.baseline_m"));
  // One value back to its default.
  panel.resetParameter("laser.threshold");
  EXPECT_DOUBLE_EQ(registry_.real("laser.threshold"), 40.0);
  EXPECT_FALSE(panel.highlightedAsChanged("laser.threshold"));
  EXPECT_TRUE(panel.highlightedAsChanged("laser.segments"));
  // A whole group, in one change (one revision), leaving the other groups alone.
  const std::uint64_t before = registry_.revision();
  panel.resetGroup("laser");
  EXPECT_EQ(registry_.revision(), before + 1);
  EXPECT_EQ(registry_.integer("laser.segments"), 23);
  EXPECT_FALSE(panel.highlightedAsChanged("laser.segments"));
  EXPECT_DOUBLE_EQ(registry_.real("vo.min_score"), 0.3);
  EXPECT_TRUE(panel.highlightedAsChanged("vo.min_score"));
  // A change made elsewhere (a preset, another thread) is highlighted too.
  registry_.set("fastslam.particles", std::int64_t{300});
  EXPECT_TRUE(waitFor([&] { return panel.highlightedAsChanged("fastslam.particles"); }));
}

TEST_F(TuningPanelTest, SearchFindsNamesAndDescriptions) {
  ParameterPanel panel(registry_);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  panel.setFilter("brightest green");  // words of laser.maxima_per_column's description
  EXPECT_FALSE(panel.itemFor("laser.maxima_per_column")->isHidden());
  EXPECT_TRUE(panel.itemFor("laser.baseline_m")->isHidden());
  EXPECT_TRUE(panel.groupItemFor("fastslam")->isHidden());
  panel.setFilter("particles");
  EXPECT_FALSE(panel.itemFor("fastslam.particles")->isHidden());
  EXPECT_FALSE(panel.groupItemFor("fastslam")->isHidden());
  EXPECT_TRUE(panel.itemFor("laser.maxima_per_column")->isHidden());
  panel.setFilter("");
  EXPECT_FALSE(panel.itemFor("laser.baseline_m")->isHidden());
}

TEST_F(TuningPanelTest, ARefusedValueIsRedWithItsReasonBesideIt) {
  ParameterPanel panel(registry_);
  QSignalSpy refused(&panel, &ParameterPanel::parameterRefused);
  typeInto(panel, "fastslam.particles", "2000000");
  EXPECT_EQ(registry_.integer("fastslam.particles"), 1000);
  ASSERT_EQ(refused.count(), 1);
  const QString reason = panel.refusalShown("fastslam.particles");
  EXPECT_TRUE(reason.contains("fastslam.particles")) << reason.toStdString();
  EXPECT_TRUE(reason.contains("maximum 100000")) << reason.toStdString();
  EXPECT_EQ(refused.at(0).at(0).toString(), reason);
  EXPECT_TRUE(panel.editorFor("fastslam.particles")->styleSheet().contains("#7a2020"));
  // The typed text stays for correcting; a good value clears the mark and the reason.
  EXPECT_EQ(qobject_cast<QLineEdit*>(panel.editorFor("fastslam.particles"))->text(), "2000000");
  typeInto(panel, "fastslam.particles", "500");
  EXPECT_EQ(registry_.integer("fastslam.particles"), 500);
  EXPECT_TRUE(panel.refusalShown("fastslam.particles").isEmpty());
  EXPECT_FALSE(panel.editorFor("fastslam.particles")->styleSheet().contains("#7a2020"));
  // motion_noise_dof 2 once passed the registry and failed in the filter: now refused here.
  typeInto(panel, "fastslam.motion_noise_dof", "2");
  EXPECT_TRUE(panel.refusalShown("fastslam.motion_noise_dof").contains("or exactly 0"))
      << panel.refusalShown("fastslam.motion_noise_dof").toStdString();
}

TEST_F(TuningPanelTest, PipelineRefusalsAreShownAtTheirFieldsUntilLifted) {
  ParameterPanel panel(registry_);
  const std::string why = "fastslam.new_landmark_probability must be at least fastslam.gate_probability";
  panel.showPipelineRefusals({{"fastslam.gate_probability", why}, {"fastslam.new_landmark_probability", why}});
  EXPECT_EQ(panel.refusalShown("fastslam.gate_probability").toStdString(), why);
  EXPECT_EQ(panel.refusalShown("fastslam.new_landmark_probability").toStdString(), why);
  EXPECT_TRUE(panel.refusalShown("laser.threshold").isEmpty());
  // The registry's listener repaints the field; the pipeline's mark stays until it is lifted.
  registry_.set("fastslam.gate_probability", 0.999);
  QTest::qWait(50);
  EXPECT_EQ(panel.refusalShown("fastslam.gate_probability").toStdString(), why);
  panel.showPipelineRefusals({});
  EXPECT_TRUE(panel.refusalShown("fastslam.gate_probability").isEmpty());
  EXPECT_TRUE(panel.refusalShown("fastslam.new_landmark_probability").isEmpty());
}

TEST_F(TuningPanelTest, PresetsRoundTrip) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  ParameterPanel panel(registry_);
  typeInto(panel, "laser.threshold", "61");
  typeInto(panel, "fastslam.particles", "250");
  const QString path = dir.filePath("tuned.yaml");
  EXPECT_TRUE(panel.savePresetTo(path).isEmpty());
  registry_.resetToDefaults();
  EXPECT_DOUBLE_EQ(registry_.real("laser.threshold"), 40.0);
  EXPECT_TRUE(panel.loadPresetFrom(path).isEmpty());
  EXPECT_DOUBLE_EQ(registry_.real("laser.threshold"), 61.0);
  EXPECT_EQ(registry_.integer("fastslam.particles"), 250);
  EXPECT_TRUE(waitFor([&] { return panel.highlightedAsChanged("laser.threshold"); }));
  // A bad preset is refused whole, with the file and line.
  QFile bad(dir.filePath("bad.yaml"));
  ASSERT_TRUE(bad.open(QIODevice::WriteOnly));
  bad.write("laser:\n  threshold: 50\n  segments: many\n");
  bad.close();
  const QString why = panel.loadPresetFrom(bad.fileName());
  EXPECT_TRUE(why.contains("bad.yaml:3")) << why.toStdString();
  EXPECT_DOUBLE_EQ(registry_.real("laser.threshold"), 61.0);
}

class TuningStationTest : public testing::StationWindowTest {
 protected:
  void SetUp() override {
    StationWindowTest::SetUp();
    registry_.set("sim.floor.texel_m", 0.002);  // a coarser floor keeps the set-up quick
  }
};

std::size_t validSegments(const core::StationStatePtr& state) {
  return state && state->laser ? state->laser->validCount() : 0;
}

TEST_F(TuningStationTest, AFilterRefusalIsShownAtTheFieldAndLaserEditsGoOnWorking) {
  MainWindow window(registry_, logger_, dir_.filePath("layout.ini"));
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.startDemo(core::loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"),
                               core::simOptionsFrom(registry_)));
  StationController* station = window.controller();
  ASSERT_TRUE(waitFor([&] { return validSegments(station->shownState()) > 10; }, 30000));
  ParameterPanel& panel = *window.parameterPanel();
  // Out of range: refused at the field by the registry.
  typeInto(panel, "fastslam.particles", "1000001");
  EXPECT_TRUE(panel.refusalShown("fastslam.particles").contains("maximum")) << panel.refusalShown("fastslam.particles").toStdString();
  // Each value in range, the pair refused by the filter: the worker reports it, the panel shows
  // it at both fields and the log has it.
  typeInto(panel, "fastslam.gate_probability", "0.99999");
  ASSERT_EQ(registry_.real("fastslam.gate_probability"), 0.99999);
  ASSERT_TRUE(waitFor([&] { return !panel.refusalShown("fastslam.gate_probability").isEmpty(); }, 20000));
  EXPECT_TRUE(panel.refusalShown("fastslam.gate_probability").contains("fastslam.new_landmark_probability"));
  EXPECT_FALSE(panel.refusalShown("fastslam.new_landmark_probability").isEmpty());
  EXPECT_TRUE(window.logPanel()->visibleText().contains("fastslam.gate_probability"));
  // A following laser.* edit still takes effect: nothing beyond 0.5 m, no valid segment.
  typeInto(panel, "laser.max_depth_m", "0.5");
  ASSERT_TRUE(waitFor([&] {
    const core::StationStatePtr s = station->shownState();
    return s && s->laser && s->refusals.count("slam") > 0 && s->laser->validCount() == 0;
  }, 20000)) << "the laser edit did not reach the pipeline";
  EXPECT_FALSE(panel.refusalShown("fastslam.gate_probability").isEmpty());
  window.grab().save(QStringLiteral(TANKSIDE_BINARY_DIR "/gui_test_refusal.png"));
  // Putting the pair right lifts the refusal at the field.
  typeInto(panel, "fastslam.gate_probability", "0.99");
  EXPECT_TRUE(waitFor([&] { return panel.refusalShown("fastslam.gate_probability").isEmpty(); }, 20000));
}

// The paper method's parameters and a wall 3 m ahead as the forward camera sees it, its laser
// lines well below saturation: the frame the frozen laser view tests hold.
struct FrozenWall {
  core::ParameterRegistry registry;
  core::ForwardCameraOptions camera_options;
  core::CameraModel camera = camera_options.camera();
  core::ForwardFrame frame;
  FrozenWall() {
    core::defineCoreParameters(registry);
    registry.setFromText("laser.method", "paper");
    frame.image_bgr = core::testing::renderWall(camera_options, 3.0).image;
    frame.header.capture = core::Stamp::fromNanoseconds(2'500'000'000);
  }
};

TEST(FrozenLaserViewTest, ALaserEditReRunsTheRangefinderOnTheFrozenFrame) {
  FrozenWall wall;
  core::ParameterRegistry& registry = wall.registry;
  const core::CameraModel& camera = wall.camera;
  const core::ForwardFrame& frame = wall.frame;

  FrozenLaserView view(registry);
  view.resize(820, 640);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.freeze(frame, camera);
  ASSERT_EQ(view.runs(), 1u);
  ASSERT_TRUE(view.result().error.empty()) << view.result().error;
  const core::LaserScan before = view.result().scan;
  ASSERT_GT(before.validCount(), 15u);
  // The overlay has every layer: the columns, their maxima in two groups, the fitted rows.
  const core::LaserOverlayGeometry& overlay = view.result().overlay;
  EXPECT_EQ(overlay.columns.size(), static_cast<std::size_t>(23 * 6));
  std::size_t upper = 0;
  std::size_t lower = 0;
  for (const auto& m : overlay.maxima) (m.group == 0 ? upper : lower) += m.group >= 0 ? 1 : 0;
  EXPECT_GT(upper, 23u);
  EXPECT_GT(lower, 23u);
  view.grab().save(QStringLiteral(TANKSIDE_BINARY_DIR "/gui_test_frozen_laser.png"));

  // Above the lines' green: the paper method finds no maximum, every segment says why.
  const std::uint64_t paints = view.canvas()->paints();
  registry.set("laser.threshold", 200.0);
  ASSERT_TRUE(waitFor([&] { return view.runs() == 2u && view.canvas()->paints() > paints; }));
  core::LaserRangefinder fresh(camera, core::laserOptionsFrom(registry));
  const core::LaserScan expected = fresh.measure(frame.image_bgr);
  const core::LaserScan& after = view.result().scan;
  ASSERT_EQ(after.segments.size(), expected.segments.size());
  for (std::size_t i = 0; i < after.segments.size(); ++i) {
    EXPECT_EQ(after.segments[i].validity, expected.segments[i].validity) << i;
    EXPECT_DOUBLE_EQ(after.segments[i].depth_m, expected.segments[i].depth_m) << i;
  }
  EXPECT_LT(after.validCount(), before.validCount());
  std::size_t labelled_no_line = 0;
  for (const auto& s : view.result().overlay.segments) labelled_no_line += s.label == "no_line" ? 1 : 0;
  EXPECT_EQ(labelled_no_line, static_cast<std::size_t>(std::count_if(
                                  expected.segments.begin(), expected.segments.end(),
                                  [](const core::LaserSegment& s) { return s.validity == core::SegmentValidity::kNoLine; })));
  ASSERT_TRUE(view.lastEditToOverlayMs().has_value());
  std::printf("frozen laser view: edit to overlay %.1f ms\n", *view.lastEditToOverlayMs());

  // Back to a threshold the lines pass: the same depths as a fresh run gives.
  registry.set("laser.threshold", 60.0);
  ASSERT_TRUE(waitFor([&] { return view.runs() == 3u; }));
  const core::LaserScan again = core::LaserRangefinder(camera, core::laserOptionsFrom(registry)).measure(frame.image_bgr);
  ASSERT_EQ(view.result().scan.validCount(), again.validCount());
  EXPECT_GT(again.validCount(), 15u);
  // Edits to other modules do not re-run it.
  registry.set("vo.min_score", 0.2);
  QTest::qWait(50);
  EXPECT_EQ(view.runs(), 3u);
  // A combination the rangefinder refuses is said, not drawn.
  registry.set("laser.min_depth_m", 9.0);
  ASSERT_TRUE(waitFor([&] { return view.runs() == 4u; }));
  EXPECT_NE(view.result().error.find("laser.min_depth_m"), std::string::npos) << view.result().error;
}

TEST(FrozenLaserViewTest, DepthLabelsDoNotOverlapAndEverySegmentSaysItsDepthOnHover) {
  FrozenWall wall;
  const core::ForwardFrame& frame = wall.frame;
  FrozenLaserView view(wall.registry);
  view.show();
  for (const QSize size : {QSize(820, 640), QSize(420, 380), QSize(1200, 700)}) {
    view.resize(size);
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
    view.freeze(frame, wall.camera);
    QTest::qWait(30);
    ASSERT_TRUE(view.result().error.empty()) << view.result().error;
    const FrozenLaserCanvas* canvas = view.canvas();
    const std::vector<std::optional<QRectF>> labels = canvas->depthLabelRects();
    const auto& segments = view.result().overlay.segments;
    ASSERT_EQ(labels.size(), segments.size());
    ASSERT_EQ(segments.size(), 23u);
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (!labels[i]) continue;
      ++drawn;
      EXPECT_TRUE(QRectF(canvas->rect()).contains(*labels[i])) << i;
      for (std::size_t j = i + 1; j < labels.size(); ++j) {
        if (!labels[j]) continue;
        const QRectF common = labels[i]->intersected(*labels[j]);
        EXPECT_FALSE(common.width() > 0.0 && common.height() > 0.0) << i << " and " << j << " at " << size.width();
      }
    }
    // Most labels find room; every segment's depth is in its tooltip wherever it has none.
    EXPECT_GE(drawn, segments.size() * 2 / 3) << size.width();
    for (const auto& s : segments) {
      // The point below the segment's label anchor, as the pointer would be.
      const QSize fitted = frame.image_bgr.cols > 0
                               ? QSize(frame.image_bgr.cols, frame.image_bgr.rows).scaled(canvas->size(), Qt::KeepAspectRatio)
                               : QSize();
      const double sx = static_cast<double>(fitted.width()) / frame.image_bgr.cols;
      const double sy = static_cast<double>(fitted.height()) / frame.image_bgr.rows;
      const QPoint at(static_cast<int>((canvas->width() - fitted.width()) / 2 + (s.label_at.u + 0.5) * sx),
                      static_cast<int>((canvas->height() - fitted.height()) / 2 + (s.label_at.v + 0.5) * sy));
      EXPECT_EQ(canvas->segmentTextAt(at).toStdString(),
                "segment " + std::to_string(s.index) + ": " + s.label);
    }
  }
  view.grab().save(QStringLiteral(TANKSIDE_BINARY_DIR "/gui_test_frozen_laser_labels.png"));
}

TEST(FrozenVoViewTest, AVoEditReRunsTheMatchOnTheFrozenPair) {
  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  // A random floor texture and the same floor 6 px to the right and 4 px down.
  cv::Mat texture(300, 340, CV_8UC1);
  cv::RNG rng(5);
  rng.fill(texture, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(texture, texture, cv::Size(5, 5), 1.2);
  core::DownwardFrame previous;
  core::DownwardFrame current;
  previous.image = texture(cv::Rect(20, 20, 300, 260)).clone();
  current.image = texture(cv::Rect(14, 16, 300, 260)).clone();
  previous.header.capture = core::Stamp::fromNanoseconds(1'000'000'000);
  current.header.capture = core::Stamp::fromNanoseconds(1'100'000'000);

  FrozenVoView view(registry);
  view.resize(900, 320);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.freeze(previous, current);
  ASSERT_EQ(view.runs(), 1u);
  ASSERT_TRUE(view.result().error.empty()) << view.result().error;
  EXPECT_TRUE(view.result().shift.valid) << view.result().shift.reason;
  EXPECT_NEAR(view.result().shift.du_px, 6.0, 0.2);
  EXPECT_NEAR(view.result().shift.dv_px, 4.0, 0.2);
  const core::ShiftDiagnostics& d = view.result().diagnostics;
  EXPECT_GT(d.template_rect.area(), 0);
  EXPECT_FALSE(d.surface.empty());
  view.grab().save(QStringLiteral(TANKSIDE_BINARY_DIR "/gui_test_frozen_vo.png"));

  // The paper method at resample factor 2: the integer peak of the resampled surface.
  registry.setAll({{"vo.method", std::string("paper")}, {"vo.resample_factor", std::int64_t{2}}});
  ASSERT_TRUE(waitFor([&] { return view.runs() == 2u; }));
  const core::VoOptions options = core::voOptionsFrom(registry);
  core::ShiftDiagnostics expected;
  const core::ShiftEstimate direct = core::estimateShift(core::prepareFrame(previous.image, options),
                                                         core::prepareFrame(current.image, options), options,
                                                         std::nullopt, std::nullopt, &expected);
  EXPECT_EQ(view.result().shift.du_px, direct.du_px);
  EXPECT_EQ(view.result().shift.dv_px, direct.dv_px);
  EXPECT_EQ(view.result().diagnostics.peak, expected.peak);
  EXPECT_EQ(view.result().diagnostics.surface.size(), expected.surface.size());
  EXPECT_EQ(view.result().diagnostics.resample_factor, 2);
  EXPECT_DOUBLE_EQ(direct.du_px, 6.0);
  EXPECT_DOUBLE_EQ(direct.dv_px, 4.0);
  // Laser edits do not re-run it.
  registry.set("laser.threshold", 50.0);
  QTest::qWait(50);
  EXPECT_EQ(view.runs(), 2u);
}

}  // namespace
}  // namespace tankside::gui
