#include "tankside/core/pipeline/mission_log_source.h"

#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "pipeline_test_log.h"

namespace tankside::core {
namespace {

using namespace std::chrono_literals;

SourceItem nextEvent(EventSource& source) {
  for (int i = 0; i < 500; ++i) {
    SourceItem item = source.next(10ms);
    if (item.kind != SourceItem::Kind::kNone) return item;
  }
  return {};
}

TEST(MissionLogSource, DescribesTheLogFromItsIndexAndPlaysItAll) {
  const std::string path = test::simulatedMissionLog("describe", 2.0, 3);
  MissionLogSourceOptions unpaced;
  unpaced.paced = false;
  auto source = MissionLogSource::open(path, unpaced);
  const SourceDescription d = source->describe();
  EXPECT_EQ(d.kind, "mission_log");
  EXPECT_TRUE(d.seekable);
  EXPECT_FALSE(d.live);
  ASSERT_TRUE(d.first_stamp && d.last_stamp && d.initial_pose);
  EXPECT_EQ(d.first_stamp->nanoseconds(), 0);
  EXPECT_NEAR(d.last_stamp->seconds(), 2.0, 0.01);
  std::size_t events = 0;
  Stamp previous;
  while (true) {
    const SourceItem item = source->next(10ms);
    if (item.kind == SourceItem::Kind::kEnd) break;
    ASSERT_EQ(item.kind, SourceItem::Kind::kEvent);
    EXPECT_GE(headerOf(*item.event).capture, previous);
    previous = headerOf(*item.event).capture;
    ++events;
  }
  // 2 s of paper-room: 61 frames of each camera, 41 headings, 201 truth poses, 4 corners.
  EXPECT_EQ(events, 61u + 61u + 41u + 201u + 4u);
  EXPECT_TRUE(source->status().ended);
  EXPECT_TRUE(source->status().problems.empty());
}

TEST(MissionLogSource, PausesStepsAndSeeksThroughTheIndex) {
  const std::string path = test::simulatedMissionLog("controls", 3.0, 3);
  MissionLogSourceOptions paused;
  paused.start_paused = true;
  auto source = MissionLogSource::open(path, paused);
  EXPECT_EQ(source->next(30ms).kind, SourceItem::Kind::kNone);
  source->stepOnce();
  const SourceItem first = nextEvent(*source);
  ASSERT_EQ(first.kind, SourceItem::Kind::kEvent);
  EXPECT_EQ(headerOf(*first.event).capture.nanoseconds(), 0);
  EXPECT_EQ(source->next(30ms).kind, SourceItem::Kind::kNone);  // one step, one event

  source->seek(Stamp::fromSeconds(2.0));
  EXPECT_EQ(source->next(10ms).kind, SourceItem::Kind::kRestart);
  source->fastForwardTo(Stamp::fromSeconds(2.5));  // even while paused, up to 2.5 s at once
  std::size_t fast = 0;
  while (true) {
    const SourceItem item = source->next(10ms);
    if (item.kind != SourceItem::Kind::kEvent) break;
    const Stamp t = headerOf(*item.event).capture;
    EXPECT_GE(t, Stamp::fromSeconds(2.0));
    EXPECT_LT(t, Stamp::fromSeconds(2.5));
    ++fast;
  }
  EXPECT_EQ(fast, 15u + 15u + 10u + 50u);  // 0.5 s of frames, headings and truth
}

TEST(MissionLogSource, ASlowConsumerMakesItLagNeverSkip) {
  const std::string path = test::simulatedMissionLog("lag", 2.0, 3);
  MissionLogSourceOptions fast;
  fast.rate = 10.0;
  auto source = MissionLogSource::open(path, fast);
  std::size_t events = 0;
  bool lagged = false;
  for (int i = 0; i < 40; ++i) {
    const SourceItem item = nextEvent(*source);
    ASSERT_EQ(item.kind, SourceItem::Kind::kEvent);
    ++events;
    if (i == 5) std::this_thread::sleep_for(300ms);  // 3 s of log at 10x: far behind
    lagged = lagged || source->status().lagging;
  }
  EXPECT_TRUE(lagged);
  EXPECT_EQ(events, 40u);
  source->setRate(50.0);
  EXPECT_EQ(source->status().rate, MissionLogSource::kMaxRate);
}

TEST(MissionLogSource, RefusesWhatItCannotPlayNamingTheFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tankside-pipeline-tests";
  std::filesystem::create_directories(dir);
  const std::string foreign = (dir / "foreign.mcap").string();
  std::ofstream(foreign) << "this is not a log";
  try {
    MissionLogSource::open(foreign);
    FAIL() << "a foreign file was opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(foreign), std::string::npos) << e.what();
  }
  EXPECT_THROW(MissionLogSource::open((dir / "trial.csv").string()), std::runtime_error);
  EXPECT_THROW(MissionLogSource::open((dir / "missing.mcap").string()), std::runtime_error);
}

}  // namespace
}  // namespace tankside::core
