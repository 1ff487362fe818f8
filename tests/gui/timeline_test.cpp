#include "timeline.h"

#include <QFontMetrics>
#include <QProgressBar>
#include <QTest>
#include <gtest/gtest.h>

#include "gui_test_support.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

QProgressBar* runBar(Timeline& timeline) {
  return timeline.findChild<QProgressBar*>(QStringLiteral("timeline_run_progress"));
}

bool fitsTheBar(Timeline& timeline) {
  QProgressBar* bar = runBar(timeline);
  const QFontMetrics metrics(bar->font());
  return metrics.horizontalAdvance(timeline.runProgressText()) < bar->contentsRect().width();
}

TEST(Timeline, TheRunsTextIsCutToItsBarAndKeepsThePercentage) {
  Timeline timeline;
  timeline.resize(360, 140);
  timeline.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&timeline));
  const QString text = QStringLiteral("running the pipeline: 72.2 of 90.0 s, with a long reason after it");
  timeline.setRunProgress(0.8, text);
  QProgressBar* bar = runBar(timeline);
  ASSERT_NE(bar, nullptr);
  EXPECT_TRUE(timeline.runProgressText().endsWith(QStringLiteral("(80%)"))) << timeline.runProgressText().toStdString();
  EXPECT_TRUE(timeline.runProgressText().startsWith(QStringLiteral("running the"))) << timeline.runProgressText().toStdString();
  EXPECT_TRUE(fitsTheBar(timeline)) << timeline.runProgressText().toStdString();
  EXPECT_EQ(bar->toolTip(), text);  // the whole text stays at hand

  // Wider: the whole text comes back once the layout has given the bar its new width.
  timeline.resize(1400, 140);
  ASSERT_TRUE(waitFor([&] { return timeline.runProgressText() == text + QStringLiteral(" (80%)"); }, 5000))
      << timeline.runProgressText().toStdString();
  // Narrower again: cut again.
  timeline.resize(300, 140);
  ASSERT_TRUE(waitFor([&] { return fitsTheBar(timeline); }, 5000)) << timeline.runProgressText().toStdString();
  EXPECT_TRUE(timeline.runProgressText().endsWith(QStringLiteral("(80%)")));
}

}  // namespace
}  // namespace tankside::gui
