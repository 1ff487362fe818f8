#include "tankside/core/model/angle.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrapAngle(0.0), 0.0);
  EXPECT_NEAR(wrapAngle(kPi), kPi, 1e-15);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-15);
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(2 * kPi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(wrapAngle(-2 * kPi - 0.25), -0.25, 1e-12);
  for (double a = -50.0; a < 50.0; a += 0.37) {
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
}

TEST(WrapAngle, PassesNonFiniteThrough) {
  EXPECT_TRUE(std::isnan(wrapAngle(std::nan(""))));
  EXPECT_TRUE(std::isinf(wrapAngle(INFINITY)));
}

TEST(Angle, DegreeConversionRoundTrips) {
  EXPECT_NEAR(degreesToRadians(180.0), kPi, 1e-15);
  EXPECT_NEAR(radiansToDegrees(degreesToRadians(37.5)), 37.5, 1e-12);
}

}  // namespace
}  // namespace tankside::core
