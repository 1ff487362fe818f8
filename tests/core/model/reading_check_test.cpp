#include "tankside/core/model/reading_check.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(ReadingCheck, AcceptsOrdinaryReadings) {
  EXPECT_FALSE(implausibleReading(HeadingMeasurement{{}, 1.2, 0.05}));
  EXPECT_FALSE(implausibleReading(VelocityOdometry{{}, 0.2, -0.1}));
  LandmarkSightings set;
  set.sightings = {{1.5, 0.3, 4}};
  EXPECT_FALSE(implausibleReading(set));
}

TEST(ReadingCheck, NamesTheKindTheFieldAndWhy) {
  EXPECT_EQ(implausibleReading(HeadingMeasurement{{}, kNan, 0.0}).value_or(""),
            "heading: heading_rad nan is not finite");
  EXPECT_EQ(implausibleReading(VelocityOdometry{{}, 1e300, 0.0}).value_or(""),
            "odom_vw: forward_mps 1e+300 is beyond the limit of 1e6");
  LandmarkSightings set;
  set.sightings = {{1.0, 0.0, 3}, {1e308, 0.1, 4}};
  EXPECT_EQ(implausibleReading(set).value_or(""), "landmarks: range_m 1e+308 is beyond the limit of 1e6");
  set.sightings = {{1.0, 0.0, kMaxLandmarkId + 1}};
  EXPECT_NE(implausibleReading(set).value_or("").find("landmark id 1000001"), std::string::npos);
  EXPECT_NE(implausibleReading(ForwardFrame{}).value_or("").find("empty"), std::string::npos);
}

TEST(ReadingCheck, AnInvalidScanReadingMayHoldNoRange) {
  RangeScanEvent scan;
  scan.scan.max_range_m = 5.0;
  scan.scan.readings = {{0.0, std::numeric_limits<double>::infinity(), 0.0, false}, {0.1, 2.0, 0.01, true}};
  EXPECT_FALSE(implausibleReading(scan));
  scan.scan.readings[1].range_m = kNan;
  EXPECT_TRUE(implausibleReading(scan));
}

}  // namespace
}  // namespace tankside::core
