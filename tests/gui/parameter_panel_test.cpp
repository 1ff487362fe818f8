#include "parameter_panel.h"

#include <thread>

#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <QSignalSpy>
#include <gtest/gtest.h>

#include "gui_test_support.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

class ParameterPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.define(core::ParameterSpec::real("laser.baseline_m", 0.10, "m", 0.01, 1.0, "spacing"));
    registry_.define(core::ParameterSpec::integer("laser.segments", 23, "", 1, 200, "segments"));
    registry_.define(core::ParameterSpec::flag("vo.subpixel", true, "sub-pixel"));
    registry_.define(core::ParameterSpec::choice("slam.filter", "ekf", {"ekf", "fastslam"}, "filter"));
  }
  core::ParameterRegistry registry_;
};

TEST_F(ParameterPanelTest, OneEditorPerParameterOfTheRightKind) {
  ParameterPanel panel(registry_);
  EXPECT_NE(qobject_cast<QLineEdit*>(panel.editorFor("laser.baseline_m")), nullptr);
  EXPECT_NE(qobject_cast<QLineEdit*>(panel.editorFor("laser.segments")), nullptr);
  EXPECT_NE(qobject_cast<QCheckBox*>(panel.editorFor("vo.subpixel")), nullptr);
  EXPECT_NE(qobject_cast<QComboBox*>(panel.editorFor("slam.filter")), nullptr);
  EXPECT_EQ(panel.editorFor("laser.nothing"), nullptr);
  EXPECT_EQ(qobject_cast<QLineEdit*>(panel.editorFor("laser.baseline_m"))->text(), "0.1");
}

TEST_F(ParameterPanelTest, AcceptedEditAppliesAtOnce) {
  ParameterPanel panel(registry_);
  QSignalSpy applied(&panel, &ParameterPanel::parameterApplied);
  auto* segments = qobject_cast<QLineEdit*>(panel.editorFor("laser.segments"));
  segments->setText("31");
  emit segments->editingFinished();
  EXPECT_EQ(registry_.integer("laser.segments"), 31);
  EXPECT_EQ(applied.count(), 1);
  qobject_cast<QCheckBox*>(panel.editorFor("vo.subpixel"))->setChecked(false);
  EXPECT_FALSE(registry_.flag("vo.subpixel"));
  auto* filter = qobject_cast<QComboBox*>(panel.editorFor("slam.filter"));
  emit filter->textActivated("fastslam");
  EXPECT_EQ(registry_.text("slam.filter"), "fastslam");
}

TEST_F(ParameterPanelTest, RefusedEditLeavesRegistryAndSaysWhy) {
  ParameterPanel panel(registry_);
  QSignalSpy refused(&panel, &ParameterPanel::parameterRefused);
  auto* baseline = qobject_cast<QLineEdit*>(panel.editorFor("laser.baseline_m"));
  for (const char* bad : {"5", "-0.1", "wide", ""}) {
    baseline->setText(bad);
    emit baseline->editingFinished();
    EXPECT_DOUBLE_EQ(registry_.real("laser.baseline_m"), 0.10) << bad;
  }
  ASSERT_EQ(refused.count(), 4);
  EXPECT_TRUE(refused.at(0).at(0).toString().contains("laser.baseline_m"));
  EXPECT_TRUE(refused.at(0).at(0).toString().contains("maximum"));
  EXPECT_FALSE(baseline->styleSheet().isEmpty()) << "a refused value is marked";
  baseline->setText("0.2");
  emit baseline->editingFinished();
  EXPECT_DOUBLE_EQ(registry_.real("laser.baseline_m"), 0.2);
  EXPECT_TRUE(panel.refusalShown("laser.baseline_m").isEmpty());
  EXPECT_FALSE(baseline->styleSheet().contains("#7a2020")) << "no longer marked refused";
}

TEST_F(ParameterPanelTest, FollowsChangesMadeOnOtherThreads) {
  ParameterPanel panel(registry_);
  std::thread worker([&] { registry_.set("laser.segments", std::int64_t{47}); });
  worker.join();
  auto* segments = qobject_cast<QLineEdit*>(panel.editorFor("laser.segments"));
  EXPECT_TRUE(waitFor([&] { return segments->text() == "47"; })) << segments->text().toStdString();
}

TEST_F(ParameterPanelTest, FilterHidesOtherParameters) {
  ParameterPanel panel(registry_);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  panel.setFilter("seg");
  // Item widgets follow their rows' visibility at the next layout pass.
  EXPECT_TRUE(waitFor([&] { return !panel.editorFor("slam.filter")->isVisible(); }));
  EXPECT_TRUE(panel.editorFor("laser.segments")->isVisible());
  panel.setFilter("");
  EXPECT_TRUE(waitFor([&] { return panel.editorFor("slam.filter")->isVisible(); }));
}

TEST_F(ParameterPanelTest, ListenerIsRemovedWithThePanel) {
  const std::size_t listeners_before = registry_.listenerCount();
  {
    ParameterPanel panel(registry_);
    EXPECT_GT(registry_.listenerCount(), listeners_before);
  }
  EXPECT_EQ(registry_.listenerCount(), listeners_before);
  // With the panel gone a change must not reach it (this would crash or be reported by ASan).
  registry_.set("laser.segments", std::int64_t{12});
  QCoreApplication::processEvents();
  EXPECT_EQ(registry_.integer("laser.segments"), 12);
}

}  // namespace
}  // namespace tankside::gui
