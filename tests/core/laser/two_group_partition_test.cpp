#include "tankside/core/laser/two_group_partition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

// Cost of the best partition by trying every assignment of every value to one of two groups.
double bruteForceCost(const std::vector<double>& values) {
  const std::size_t n = values.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::uint32_t mask = 1; mask + 1 < (1u << n); ++mask) {
    double sum[2] = {0.0, 0.0};
    double count[2] = {0.0, 0.0};
    for (std::size_t i = 0; i < n; ++i) {
      const int g = (mask >> i) & 1u;
      sum[g] += values[i];
      count[g] += 1.0;
    }
    double cost = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const int g = (mask >> i) & 1u;
      const double d = values[i] - sum[g] / count[g];
      cost += d * d;
    }
    best = std::min(best, cost);
  }
  return best;
}

TEST(TwoGroupPartition, MatchesBruteForceOnRandomData) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 2 + rng() % 11;
    std::vector<double> values;
    // Integer rows (as the paper's maxima are), real values and clustered values all occur.
    const int kind = trial % 3;
    for (std::size_t i = 0; i < n; ++i) {
      if (kind == 0) values.push_back(static_cast<double>(rng() % 40));
      if (kind == 1) values.push_back(std::uniform_real_distribution<double>(-5.0, 5.0)(rng));
      if (kind == 2) values.push_back((rng() % 2 == 0 ? 100.0 : 130.0) + std::normal_distribution<double>(0.0, 2.0)(rng));
    }
    const bool all_equal = std::all_of(values.begin(), values.end(), [&](double v) { return v == values[0]; });
    const TwoGroupPartition p = partitionIntoTwoGroups(values);
    if (all_equal) {
      EXPECT_EQ(p.high_count, 0u);
      continue;
    }
    EXPECT_NEAR(p.cost, bruteForceCost(values), 1e-7 * (1.0 + p.cost)) << "trial " << trial;
    ASSERT_EQ(p.low_count + p.high_count, n);
    // The split separates the groups and the means are the groups' means.
    double low_sum = 0.0;
    double high_sum = 0.0;
    std::size_t low_n = 0;
    for (double v : values) {
      if (v < p.split) {
        low_sum += v;
        ++low_n;
      } else {
        high_sum += v;
      }
    }
    EXPECT_EQ(low_n, p.low_count);
    EXPECT_NEAR(p.low_mean, low_sum / static_cast<double>(p.low_count), 1e-9);
    EXPECT_NEAR(p.high_mean, high_sum / static_cast<double>(p.high_count), 1e-9);
    EXPECT_LT(p.low_mean, p.high_mean);
  }
}

TEST(TwoGroupPartition, FindsTheGlobalOptimumWhereTwoMeansFromASeedWouldNot) {
  // Lloyd's iteration seeded with the two smallest values stops at {0} vs the rest; the
  // optimum puts 0, 1 and 2 together.
  const std::vector<double> values = {0.0, 1.0, 2.0, 10.0, 10.5, 11.0};
  const TwoGroupPartition p = partitionIntoTwoGroups(values);
  EXPECT_EQ(p.low_count, 3u);
  EXPECT_DOUBLE_EQ(p.low_mean, 1.0);
  EXPECT_DOUBLE_EQ(p.high_mean, 10.5);
}

TEST(TwoGroupPartition, DegenerateInputs) {
  EXPECT_EQ(partitionIntoTwoGroups({}).low_count, 0u);
  const std::vector<double> one = {5.0};
  const TwoGroupPartition single = partitionIntoTwoGroups(one);
  EXPECT_EQ(single.low_count, 1u);
  EXPECT_EQ(single.high_count, 0u);
  const std::vector<double> same = {3.0, 3.0, 3.0};
  EXPECT_EQ(partitionIntoTwoGroups(same).high_count, 0u);
}

}  // namespace
}  // namespace tankside::core
