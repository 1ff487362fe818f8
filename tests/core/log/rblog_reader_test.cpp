#include "tankside/core/log/rblog_reader.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

std::vector<SensorEvent> readAll(const std::string& text) {
  std::istringstream in(text);
  RblogReader reader(in, "mission.rblog");
  std::vector<SensorEvent> events;
  while (auto e = reader.next()) events.push_back(std::move(*e));
  return events;
}

std::string errorOf(const std::string& text) {
  try {
    readAll(text);
  } catch (const RblogError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

TEST(RblogReader, ReadsEveryRecordKind) {
  const auto events = readAll(
      "\n# rblog 1\n"
      "# a comment\n"
      "0 truth_landmark 6 0.5 -4.25\n"
      "0 truth 2.2 4.2 -1.76\n"
      "0.5 odom_vw 0.1 -0.02   # trailing comment\n"
      "0.75\todom_delta 0.01\t0.002 0.003\n"
      "1.0 vo 0.02 -0.001\n"
      "1.0 heading 3.0\n"
      "1.25 scan -1.5 0.5 10 1 0 nan 12\n");
  ASSERT_EQ(events.size(), 7u);
  const auto& lm = std::get<GroundTruthLandmark>(events[0]);
  EXPECT_EQ(lm.id, 6);
  EXPECT_DOUBLE_EQ(lm.position_m.y(), -4.25);
  EXPECT_DOUBLE_EQ(std::get<GroundTruthPose>(events[1]).world_from_body.theta(), -1.76);
  const auto& vw = std::get<VelocityOdometry>(events[2]);
  EXPECT_DOUBLE_EQ(vw.forward_mps, 0.1);
  EXPECT_DOUBLE_EQ(vw.yaw_rate_radps, -0.02);
  EXPECT_EQ(vw.header.capture.nanoseconds(), 500'000'000);
  EXPECT_DOUBLE_EQ(std::get<PoseDeltaOdometry>(events[3]).previous_from_current.y(), 0.002);
  EXPECT_DOUBLE_EQ(std::get<TranslationOdometry>(events[4]).delta_m.x(), 0.02);
  EXPECT_DOUBLE_EQ(std::get<HeadingMeasurement>(events[5]).heading_rad, 3.0);
  const auto& scan = std::get<RangeScanEvent>(events[6]).scan;
  ASSERT_EQ(scan.readings.size(), 4u);
  EXPECT_TRUE(scan.readings[0].valid);
  EXPECT_FALSE(scan.readings[1].valid);
  EXPECT_FALSE(scan.readings[2].valid);
  EXPECT_FALSE(scan.readings[3].valid) << "12 m is beyond the 10 m maximum";
  EXPECT_DOUBLE_EQ(scan.readings[3].bearing_rad, 0.0);
}

TEST(RblogReader, LandmarksWithOneTimeFormOneObservationSet) {
  const auto events = readAll(
      "# rblog 1\n"
      "1 landmark 2.0 0.1 7\n"
      "1 landmark 3.0 -0.2 8\n"
      "1 heading 0.5\n"
      "2 landmark 1.5 0.0\n"
      "3 landmark 1.0 0.3 9\n");
  ASSERT_EQ(events.size(), 4u);
  const auto& first = std::get<LandmarkSightings>(events[0]);
  ASSERT_EQ(first.sightings.size(), 2u);
  EXPECT_EQ(first.sightings[1].id, 8);
  EXPECT_DOUBLE_EQ(first.sightings[1].bearing_rad, -0.2);
  EXPECT_TRUE(std::holds_alternative<HeadingMeasurement>(events[1]));
  const auto& second = std::get<LandmarkSightings>(events[2]);
  ASSERT_EQ(second.sightings.size(), 1u);
  EXPECT_FALSE(second.sightings[0].id.has_value());
  EXPECT_EQ(std::get<LandmarkSightings>(events[3]).sightings.size(), 1u);
}

TEST(RblogReader, ErrorsNameFileLineAndReason) {
  EXPECT_EQ(errorOf("# rblog 1\n1 landmark 2.0\n"),
            "mission.rblog:2: landmark: expected 2 or 3 fields, got 1");
  EXPECT_EQ(errorOf("# rblog 1\n\n# c\n1 teleport 1 2\n"),
            "mission.rblog:4: unknown record type 'teleport'");
  EXPECT_EQ(errorOf("# rblog 1\n1 odom_vw 0.1\n"), "mission.rblog:2: odom_vw: expected 2 fields, got 1");
  EXPECT_EQ(errorOf("# rblog 1\n1 heading nan\n"),
            "mission.rblog:2: heading: theta 'nan' is not a finite number");
  EXPECT_EQ(errorOf("# rblog 1\n1 heading 0.3x\n"),
            "mission.rblog:2: heading: theta '0.3x' is not a finite number");
  EXPECT_EQ(errorOf("# rblog 1\n2 heading 0\n1 heading 0\n"),
            "mission.rblog:3: time goes backwards (1 after 2)");
  EXPECT_EQ(errorOf("# rblog 1\n1 landmark 2 0.1 -3\n"),
            "mission.rblog:2: landmark: id '-3' is not an integer in [0, 1000000]");
  EXPECT_EQ(errorOf("# rblog 1\n1 landmark 2 0.1 3.5\n"),
            "mission.rblog:2: landmark: id '3.5' is not an integer in [0, 1000000]");
  EXPECT_NE(errorOf("# rblog 1\n1 scan 0 0.1 10\n").find("mission.rblog:2: scan:"), std::string::npos);
  EXPECT_NE(errorOf("# rblog 1\n1 scan 0 0.1 -5 1\n").find("max_range"), std::string::npos);
  EXPECT_NE(errorOf("# rblog 1\n1 scan 0 0.1 5 1 x\n").find("range 2 'x'"), std::string::npos);
  EXPECT_NE(errorOf("# rblog 1\nabc heading 0\n").find("mission.rblog:2: time 'abc'"), std::string::npos);
  EXPECT_NE(errorOf("# rblog 1\ninf heading 0\n").find("not finite"), std::string::npos);
  EXPECT_NE(errorOf("# rblog 1\n1e12 heading 0\n").find("mission.rblog:2: time 1e12 s is out of range"),
            std::string::npos);
  EXPECT_NE(errorOf("# rblog 1\n5\n").find("mission.rblog:2:"), std::string::npos);
}

TEST(RblogReader, RefusesFilesWithoutTheVersionLine) {
  EXPECT_NE(errorOf("0 heading 1\n").find("mission.rblog:1: not an rblog file"), std::string::npos);
  EXPECT_NE(errorOf("# rblog 2\n").find("not an rblog file"), std::string::npos);
  EXPECT_NE(errorOf("").find("empty file"), std::string::npos);
  EXPECT_NE(errorOf("\n\n").find("empty file"), std::string::npos);
}

TEST(RblogReader, EventsBeforeAnErrorAreKept) {
  std::istringstream in("# rblog 1\n1 heading 0.1\n2 heading 0.2\n3 heading\n");
  RblogReader reader(in, "m.rblog");
  ASSERT_TRUE(reader.next().has_value());
  ASSERT_TRUE(reader.next().has_value());
  EXPECT_THROW(reader.next(), RblogError);
  EXPECT_EQ(reader.lineNumber(), 4u);
}

TEST(RblogReader, AMissingFileIsLineZeroAndItsMessageNamesNoLine) {
  try {
    readRblogFile("/nonexistent/x.rblog");
    FAIL();
  } catch (const RblogError& e) {
    EXPECT_EQ(e.line(), 0u);
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/x.rblog: ", 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find(":0:"), std::string::npos) << e.what();
  }
}

// Hostile text logs: each refused with its line, the field and the limit, in a short reason.
TEST(RblogReader, AbsurdMagnitudesAreRefusedWithTheirLineAndField) {
  const std::string odometry = errorOf("# rblog 1\n0 heading 0.5\n1 odom_vw 1e300 0\n");
  EXPECT_EQ(odometry, "mission.rblog:3: odom_vw: forward_mps 1e+300 is beyond the limit of 1e6");
  const std::string range = errorOf("# rblog 1\n2 landmark 1e308 0.1 4\n");
  EXPECT_NE(range.find("mission.rblog:2: landmark: range or bearing beyond the limit"), std::string::npos)
      << range;
  EXPECT_NE(errorOf("# rblog 1\n2 landmark 1 0.1 99999999\n").find("not an integer in [0, 1000000]"),
            std::string::npos);
}

TEST(RblogReader, AHugeTokenIsCutInTheReason) {
  const std::string m = errorOf("# rblog 1\n1 heading " + std::string(500'000, '9') + "z\n");
  EXPECT_LT(m.size(), 200u) << m.substr(0, 300);
  EXPECT_EQ(m.rfind("mission.rblog:2: heading: theta '999", 0), 0u) << m.substr(0, 300);
}

TEST(RblogReader, ALineBeyondTheLimitIsRefusedWithoutReadingItWhole) {
  const std::string m = errorOf("# rblog 1\n0 heading 0\n" + std::string(kMaxRblogLineBytes + 10, ' ') + "\n");
  EXPECT_EQ(m, "mission.rblog:3: line longer than the limit of 1048576 bytes");
}

TEST(RblogReader, AFifoADeviceOrADirectoryIsRefusedAtLineZero) {
  for (const std::string path : {"/dev/zero", "/tmp"}) {
    try {
      readRblogFile(path);
      ADD_FAILURE() << path << " was read as a log";
    } catch (const RblogError& e) {
      EXPECT_EQ(e.line(), 0u);
      EXPECT_NE(std::string(e.what()).find("must be a regular file"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tankside::core
