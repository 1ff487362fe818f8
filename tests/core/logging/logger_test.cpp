#include "tankside/core/logging/logger.h"

#include <sstream>

#include <gtest/gtest.h>

#include "tankside/core/logging/log_parameters.h"

namespace tankside::core {
namespace {

using std::chrono::milliseconds;

TEST(Logger, SinksReceiveRecordsAtOrAboveTheLevel) {
  Logger logger;
  auto sink = std::make_shared<MemoryLogSink>();
  logger.addSink(sink);
  logger.setMinimumLevel(LogLevel::kWarning);
  logger.info("laser", "hidden");
  logger.warning("laser", "shown");
  logger.error("link", "also shown");
  const auto records = sink->records();
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].message, "shown");
  EXPECT_EQ(records[1].component, "link");
  EXPECT_EQ(records[1].level, LogLevel::kError);
}

TEST(Logger, RemovedSinkGetsNothingMore) {
  Logger logger;
  auto sink = std::make_shared<MemoryLogSink>();
  logger.addSink(sink);
  logger.info("a", "one");
  logger.removeSink(sink);
  logger.info("a", "two");
  EXPECT_EQ(sink->records().size(), 1u);
}

TEST(Logger, RateLimitHoldsBackAndCountsRepeats) {
  std::chrono::steady_clock::time_point now{};
  Logger logger([&] { return now; });
  auto sink = std::make_shared<MemoryLogSink>();
  logger.addSink(sink);
  for (int i = 0; i < 10; ++i) {
    logger.logEvery("no-light", milliseconds(1000), LogLevel::kWarning, "laser", "no laser light");
    now += milliseconds(100);
  }
  // t = 1000 ms: the interval has passed, the next record reports the 9 held back.
  logger.logEvery("no-light", milliseconds(1000), LogLevel::kWarning, "laser", "no laser light");
  logger.logEvery("other-key", milliseconds(1000), LogLevel::kWarning, "vo", "low texture");
  const auto records = sink->records();
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0].suppressed, 0u);
  EXPECT_EQ(records[1].suppressed, 9u);
  EXPECT_EQ(records[2].component, "vo");
  EXPECT_NE(formatLogRecord(records[1]).find("(9 more suppressed)"), std::string::npos);
}

TEST(Logger, StreamSinkWritesOneLinePerRecord) {
  std::ostringstream out;
  Logger logger;
  logger.addSink(std::make_shared<StreamLogSink>(out));
  logger.warning("params", "laser.threshold: 300 is above the maximum 255");
  logger.error("log", "mission.mcap: truncated chunk at offset 4096");
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2);
  EXPECT_EQ(text.rfind("W ", 0), 0u) << text;
  EXPECT_NE(text.find("params: laser.threshold"), std::string::npos);
  EXPECT_NE(text.find("\nE "), std::string::npos);
}

TEST(Logger, MemorySinkKeepsTheNewest) {
  MemoryLogSink sink(3);
  for (int i = 0; i < 5; ++i) sink.write(LogRecord{LogLevel::kInfo, {}, "c", std::to_string(i), 0});
  const auto records = sink.records();
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records.front().message, "2");
  EXPECT_EQ(records.back().message, "4");
}

TEST(LogParameters, LevelComesFromTheRegistry) {
  ParameterRegistry registry;
  defineLogParameters(registry);
  EXPECT_EQ(logLevelFrom(registry), LogLevel::kInfo);
  registry.setFromText("log.level", "error");
  EXPECT_EQ(logLevelFrom(registry), LogLevel::kError);
}

}  // namespace
}  // namespace tankside::core
