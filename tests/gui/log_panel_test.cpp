#include "log_panel.h"

#include <thread>

#include <QSignalSpy>
#include <gtest/gtest.h>

#include "gui_test_support.h"

namespace tankside::gui {
namespace {

using testing::waitFor;

TEST(LogPanel, ShowsRecordsLoggedFromAnyThread) {
  core::Logger logger;
  LogPanel panel(logger);
  QSignalSpy problems(&panel, &LogPanel::problemLogged);
  std::thread worker([&] {
    for (int i = 0; i < 50; ++i) logger.info("pipeline", "step " + std::to_string(i));
    logger.warning("laser", "no laser light in 23 of 23 segments");
  });
  worker.join();
  ASSERT_TRUE(waitFor([&] { return panel.recordCount() == 51; }));
  EXPECT_TRUE(panel.visibleText().contains("pipeline: step 49"));
  EXPECT_TRUE(panel.visibleText().contains("laser: no laser light"));
  ASSERT_EQ(problems.count(), 1);
  EXPECT_TRUE(problems.at(0).at(0).toString().startsWith("laser:"));
}

TEST(LogPanel, DetachesFromTheLoggerWhenDestroyed) {
  core::Logger logger;
  const std::size_t sinks_before = logger.sinkCount();
  {
    LogPanel panel(logger);
    EXPECT_EQ(logger.sinkCount(), sinks_before + 1);
  }
  EXPECT_EQ(logger.sinkCount(), sinks_before);
  // Nothing may reach the destroyed panel (this would crash or be reported by ASan).
  logger.error("station", "after the panel is gone");
  QCoreApplication::processEvents();
}

}  // namespace
}  // namespace tankside::gui
