#include "tankside/core/log/parameter_change_log.h"

#include <thread>

#include <gtest/gtest.h>

#include "mcap_test_support.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/operator.pb.h"

namespace tankside::core::log {
namespace {

using testing::TempDir;

TEST(ParameterChangeLog, EveryChangeWhileRecordingBecomesARecordInOrder) {
  TempDir dir;
  ParameterRegistry registry;
  registry.define(ParameterSpec::real("laser.threshold", 40.0, "DN", 0.0, 255.0, "threshold"));
  registry.define(ParameterSpec::integer("fastslam.particles", 1000, "", 1, 100000, "particles"));
  registry.set("laser.threshold", 41.0);  // before recording: not in the log
  MissionMetadata metadata;
  metadata.parameters = {{"laser.threshold", "41.0"}, {"fastslam.particles", "1000"}};
  double now_s = 10.0;
  {
    MissionRecorder recorder(dir.file("tuned.mcap"), metadata);
    ParameterChangeLog changes(registry, "panel", [&] { return Stamp::fromSeconds(now_s); });
    registry.set("laser.threshold", 55.0);
    now_s = 11.5;
    std::thread other([&] { registry.set("fastslam.particles", std::int64_t{300}); });  // any thread
    other.join();
    registry.set("laser.threshold", 55.0);  // no change, no record
    EXPECT_THROW(registry.set("laser.threshold", 300.0), ParameterError);  // refused, no record
    EXPECT_EQ(changes.pending(), 2u);
    EXPECT_EQ(changes.writeTo(recorder), 2u);
    EXPECT_EQ(changes.pending(), 0u);
    EXPECT_EQ(changes.refused(), 0u);
  }
  registry.set("laser.threshold", 60.0);  // after recording: the log is closed, nothing happens
  const McapReader reader = McapReader::open(dir.file("tuned.mcap"));
  std::vector<tankside::ParameterChange> read;
  reader.readMessages({}, [&](const McapMessageView& m) {
    if (m.channel->topic == kParameterChangeTopic) {
      read.emplace_back().ParseFromArray(m.data, static_cast<int>(m.size));
    }
    return true;
  });
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].name(), "laser.threshold");
  EXPECT_EQ(read[0].value(), "55.0");
  EXPECT_EQ(read[0].source(), "panel");
  EXPECT_EQ(read[0].timestamp().seconds(), 10);
  EXPECT_EQ(read[1].name(), "fastslam.particles");
  EXPECT_EQ(read[1].value(), "300");
  EXPECT_EQ(read[1].timestamp().seconds(), 11);
  EXPECT_EQ(read[1].timestamp().nanos(), 500000000);
}

}  // namespace
}  // namespace tankside::core::log
