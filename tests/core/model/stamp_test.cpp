#include "tankside/core/model/stamp.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

TEST(Stamp, SecondsRoundTripToTheNanosecond) {
  const Stamp s = Stamp::fromSeconds(12.345678901);
  EXPECT_EQ(s.nanoseconds(), 12'345'678'901);
  EXPECT_NEAR(s.seconds(), 12.345678901, 1e-9);
}

TEST(Stamp, DifferencesAndOffsetsAreInNanoseconds) {
  const Stamp a = Stamp::fromNanoseconds(1'000);
  const Stamp b = a + 2'500;
  EXPECT_EQ(b - a, 2'500);
  EXPECT_LT(a, b);
  EXPECT_DOUBLE_EQ(nanosecondsToSeconds(b - a), 2.5e-6);
}

TEST(Stamp, RefusesNonFiniteAndOverflowingSeconds) {
  EXPECT_THROW(Stamp::fromSeconds(std::nan("")), std::invalid_argument);
  EXPECT_THROW(Stamp::fromSeconds(INFINITY), std::invalid_argument);
  EXPECT_THROW(Stamp::fromSeconds(1e10), std::invalid_argument);
}

TEST(Stamp, FormatsWithNanosecondDigits) {
  EXPECT_EQ(Stamp::fromNanoseconds(12'000'000'007).toString(), "12.000000007");
  EXPECT_EQ(Stamp::fromNanoseconds(-500'000'000).toString(), "-0.500000000");
  EXPECT_EQ(Stamp::fromNanoseconds(-1'500'000'000).toString(), "-1.500000000");
}

}  // namespace
}  // namespace tankside::core
