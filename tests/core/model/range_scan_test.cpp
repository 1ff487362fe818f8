#include "tankside/core/model/range_scan.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

TEST(RangeScan, EvenBeamsMarkMissingReturnsInvalid) {
  const RangeScan scan =
      RangeScan::fromEvenBeams(-0.5, 0.25, 10.0, {1.0, 0.0, -1.0, 10.0, std::nan(""), 9.99});
  ASSERT_EQ(scan.readings.size(), 6u);
  EXPECT_TRUE(scan.readings[0].valid);
  EXPECT_FALSE(scan.readings[1].valid);
  EXPECT_FALSE(scan.readings[2].valid);
  EXPECT_FALSE(scan.readings[3].valid);
  EXPECT_FALSE(scan.readings[4].valid);
  EXPECT_TRUE(scan.readings[5].valid);
  EXPECT_EQ(scan.validCount(), 2u);
  EXPECT_DOUBLE_EQ(scan.readings[5].bearing_rad, 0.75);
}

TEST(RangeScan, PointsAreInTheBodyFrame) {
  const RangeScan scan = RangeScan::fromEvenBeams(0.0, M_PI / 2, 5.0, {2.0, 3.0});
  EXPECT_TRUE(scan.pointOf(0).isApprox(Eigen::Vector2d(2.0, 0.0)));
  EXPECT_NEAR(scan.pointOf(1).x(), 0.0, 1e-12);
  EXPECT_NEAR(scan.pointOf(1).y(), 3.0, 1e-12);
}

TEST(RangeScan, RefusesBadGeometry) {
  EXPECT_THROW(RangeScan::fromEvenBeams(0.0, 0.1, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(RangeScan::fromEvenBeams(std::nan(""), 0.1, 5.0, {}), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
