#include "tankside/core/log/logged_tank_outline.h"

#include <gtest/gtest.h>

#include "mcap_test_support.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/tank.pb.h"

namespace tankside::core::log {
namespace {

using testing::TempDir;

const std::vector<std::vector<Eigen::Vector2d>> kRoom = {
    {{0.0, 0.0}, {6.0, 0.0}, {6.0, 4.0}, {0.0, 4.0}},
    {{2.0, 1.5}, {2.5, 1.5}, {2.5, 2.0}, {2.0, 2.0}},
};

std::string logWith(const TempDir& dir, const std::string& name, MissionMetadata metadata,
                    const std::function<void(MissionRecorder&)>& more = {}) {
  const std::string path = dir.file(name);
  MissionRecorder recorder(path, std::move(metadata));
  HeadingMeasurement h;
  h.header.capture = Stamp::fromSeconds(1.0);
  recorder.record(h);
  if (more) more(recorder);
  recorder.close();
  return path;
}

TEST(LoggedTankOutline, TheRecordersOutlineReadsBackAndAnOlderLogHasNone) {
  TempDir dir;
  MissionMetadata with;
  with.tank_outline_m = kRoom;
  with.tank_name = "room";
  std::vector<std::string> problems;
  EXPECT_EQ(readLoggedTankOutline(McapReader::open(logWith(dir, "with.mcap", with)), &problems),
            kRoom);
  EXPECT_TRUE(problems.empty());
  EXPECT_TRUE(
      readLoggedTankOutline(McapReader::open(logWith(dir, "without.mcap", {})), &problems).empty());
  EXPECT_TRUE(problems.empty());
}

TEST(LoggedTankOutline, ABadOutlineIsSkippedWithTheReasonAndTheDescriptionsOutlineServes) {
  TempDir dir;
  // A live link's log: no /tank/outline, the vehicle's description bytes on
  // /vehicle/description (fields 1 and 6 of tankside.link.VehicleDescription; see tank.proto).
  tankside::TankOutline described;
  described.set_name("vehicle");
  for (const auto& polygon : kRoom) {
    tankside::TankPolygon* p = described.add_polygons();
    for (const auto& v : polygon) {
      tankside::Pose2* vertex = p->add_vertices();
      vertex->set_x_m(v.x());
      vertex->set_y_m(v.y());
    }
  }
  tankside::TankOutline degenerate;
  degenerate.add_polygons()->add_vertices()->set_x_m(1.0);
  const std::string path = logWith(dir, "live.mcap", {}, [&](MissionRecorder& r) {
    r.recordMessage(kVehicleDescriptionTopic, degenerate, Stamp::fromSeconds(1.0),
                    Stamp::fromSeconds(1.0), 0);
    r.recordMessage(kVehicleDescriptionTopic, described, Stamp::fromSeconds(3.0),
                    Stamp::fromSeconds(3.0), 1);
  });
  std::vector<std::string> problems;
  EXPECT_EQ(readLoggedTankOutline(McapReader::open(path), &problems), kRoom);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("/vehicle/description: polygon 0 has 1 vertices, fewer than 3"),
            std::string::npos)
      << problems[0];
}

}  // namespace
}  // namespace tankside::core::log
