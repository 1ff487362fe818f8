#include "tankside/core/log/rblog_writer.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "tankside/core/log/rblog_reader.h"

namespace tankside::core {
namespace {

EventHeader at(double t) {
  EventHeader h;
  h.capture = Stamp::fromSeconds(t);
  h.receive = h.capture;
  return h;
}

TEST(RblogWriter, RoundTripsEveryRecordKindExactly) {
  LandmarkSightings sightings{at(1.5)};
  sightings.sightings = {{2.0, 0.1, 7}, {3.3, -0.3, std::nullopt}};
  TranslationOdometry vo{at(1.0)};
  vo.delta_m = {0.1 / 3.0, -1e-7};
  GroundTruthLandmark truth_lm{at(0.0)};
  truth_lm.id = 12;
  truth_lm.position_m = {1.25, -3.5};
  const std::vector<SensorEvent> events = {
      truth_lm,
      GroundTruthPose{at(0.0), Pose2(0.1, 0.2, 3.0)},
      VelocityOdometry{at(0.25), 0.3, -0.123456789012345},
      PoseDeltaOdometry{at(0.5), Pose2(0.01, -0.002, 0.3)},
      vo,
      HeadingMeasurement{at(1.0), -2.5, 0.0},
      sightings,
      RangeScanEvent{at(2.0), RangeScan::fromEvenBeams(-0.5, 0.25, 8.0, {1.0, 0.0, 7.5, 9.0, 2.25})}};

  std::ostringstream out;
  RblogWriter writer(out, {"written by a test", "second line"});
  for (const auto& e : events) ASSERT_TRUE(writer.write(e));

  std::istringstream in(out.str());
  RblogReader reader(in, "roundtrip");
  std::vector<SensorEvent> back;
  while (auto e = reader.next()) back.push_back(std::move(*e));
  ASSERT_EQ(back.size(), events.size()) << out.str();
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(headerOf(back[i]).capture, headerOf(events[i]).capture) << i;
    EXPECT_STREQ(eventKindName(back[i]), eventKindName(events[i])) << i;
  }
  EXPECT_DOUBLE_EQ(std::get<VelocityOdometry>(back[2]).yaw_rate_radps, -0.123456789012345);
  EXPECT_EQ(std::get<TranslationOdometry>(back[4]).delta_m, vo.delta_m);
  const auto& s = std::get<LandmarkSightings>(back[6]).sightings;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].id, 7);
  EXPECT_FALSE(s[1].id.has_value());
  const auto& scan = std::get<RangeScanEvent>(back[7]).scan;
  ASSERT_EQ(scan.readings.size(), 5u);
  EXPECT_FALSE(scan.readings[1].valid);
  EXPECT_FALSE(scan.readings[3].valid);
  EXPECT_DOUBLE_EQ(scan.readings[4].range_m, 2.25);
  EXPECT_EQ(std::get<GroundTruthLandmark>(back[0]).position_m, truth_lm.position_m);
}

TEST(RblogWriter, VisualOdometryStaysATranslationInRblog) {
  // rblog `vo` has no field for the turn (formats.md): the record keeps its two fields.
  TranslationOdometry vo{at(1.0)};
  vo.delta_m = {0.25, -0.5};
  vo.rotation_rad = 0.01;
  vo.rotation_variance_rad2 = 1e-8;
  std::ostringstream out;
  RblogWriter writer(out, {});
  ASSERT_TRUE(writer.write(vo));
  EXPECT_NE(out.str().find("1 vo 0.25 -0.5\n"), std::string::npos) << out.str();
  std::istringstream in(out.str());
  RblogReader reader(in, "vo");
  const auto back = reader.next();
  ASSERT_TRUE(back.has_value());
  EXPECT_FALSE(std::get<TranslationOdometry>(*back).rotation_rad.has_value());
}

TEST(RblogWriter, RefusesWhatRblogCannotHold) {
  std::ostringstream out;
  RblogWriter writer(out);
  const auto before = out.str();
  std::string why;
  EXPECT_FALSE(writer.write(ForwardFrame{at(1.0), {}}, &why));
  EXPECT_NE(why.find("forward_frame"), std::string::npos);
  RangeScan uneven;
  uneven.max_range_m = 5.0;
  uneven.readings = {{0.0, 1.0, 0.0, true}, {0.1, 1.0, 0.0, true}, {0.35, 1.0, 0.0, true}};
  EXPECT_FALSE(writer.write(RangeScanEvent{at(1.0), uneven}, &why));
  EXPECT_NE(why.find("evenly"), std::string::npos);
  EXPECT_EQ(out.str(), before);
}

TEST(RblogWriter, NeverWritesALineTheReaderWouldRefuse) {
  std::ostringstream out;
  RblogWriter writer(out);
  std::string why;
  EXPECT_FALSE(writer.write(HeadingMeasurement{{}, std::nan(""), 0.0}, &why));
  EXPECT_EQ(why, "heading: heading_rad nan is not finite");
  EXPECT_FALSE(writer.write(VelocityOdometry{{}, 1e300, 0.0}, &why));
  EXPECT_EQ(out.str().find("heading nan"), std::string::npos) << out.str();
  EXPECT_EQ(out.str(), "# rblog 1\n");
}

TEST(RblogWriter, NumbersReadBackExactly) {
  for (const double v : {0.1, 1.0 / 3.0, -2.5e-12, 123456789.125, 0.0}) {
    EXPECT_EQ(std::stod(formatRblogNumber(v)), v);
  }
  EXPECT_EQ(formatRblogNumber(std::nan("")), "nan");
  EXPECT_EQ(formatRblogNumber(0.25), "0.25");
}

}  // namespace
}  // namespace tankside::core
