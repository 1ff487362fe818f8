#include "tankside/core/model/sensor_event.h"

#include <algorithm>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

EventHeader headerAt(std::int64_t capture_ns, std::uint64_t sequence) {
  EventHeader h;
  h.capture = Stamp::fromNanoseconds(capture_ns);
  h.receive = Stamp::fromNanoseconds(capture_ns + 1'000'000);
  h.sequence = sequence;
  return h;
}

TEST(SensorEvent, HeaderIsReachableForEveryKind) {
  std::vector<SensorEvent> events = {
      ForwardFrame{headerAt(1, 1), {}},      DownwardFrame{headerAt(2, 2), {}},
      HeadingMeasurement{headerAt(3, 3)},    VelocityOdometry{headerAt(4, 4)},
      PoseDeltaOdometry{headerAt(5, 5)},     TranslationOdometry{headerAt(6, 6)},
      LandmarkSightings{headerAt(7, 7), {}}, RangeScanEvent{headerAt(8, 8), {}},
      PilotCommand{headerAt(9, 9)},          GroundTruthPose{headerAt(10, 10)},
      GroundTruthLandmark{headerAt(11, 11)}};
  std::set<std::string> names;
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(headerOf(events[i]).capture.nanoseconds(), static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(headerOf(events[i]).sequence, i + 1);
    names.insert(eventKindName(events[i]));
  }
  EXPECT_EQ(names.size(), events.size()) << "kind names must be distinct";
}

TEST(SensorEvent, OnlyTruthKindsAreTruth) {
  EXPECT_TRUE(isTruth(GroundTruthPose{}));
  EXPECT_TRUE(isTruth(GroundTruthLandmark{}));
  EXPECT_FALSE(isTruth(HeadingMeasurement{}));
  EXPECT_FALSE(isTruth(ForwardFrame{}));
  EXPECT_FALSE(isTruth(LandmarkSightings{}));
}

TEST(SensorEvent, MutableHeaderWritesThrough) {
  SensorEvent e = HeadingMeasurement{headerAt(5, 1), 0.5, 0.01};
  headerOf(e).receive = Stamp::fromNanoseconds(99);
  EXPECT_EQ(std::get<HeadingMeasurement>(e).header.receive.nanoseconds(), 99);
  EXPECT_DOUBLE_EQ(std::get<HeadingMeasurement>(e).heading_rad, 0.5);
}

TEST(SensorEvent, StableSortByCaptureKeepsArrivalOrderOfTies) {
  std::vector<SensorEvent> events = {HeadingMeasurement{headerAt(30, 1)},
                                     VelocityOdometry{headerAt(10, 2)},
                                     HeadingMeasurement{headerAt(10, 3)},
                                     GroundTruthPose{headerAt(20, 4)}};
  std::stable_sort(events.begin(), events.end(), capturedBefore);
  std::vector<std::uint64_t> order;
  for (const auto& e : events) order.push_back(headerOf(e).sequence);
  EXPECT_EQ(order, (std::vector<std::uint64_t>{2, 3, 4, 1}));
}

}  // namespace
}  // namespace tankside::core
