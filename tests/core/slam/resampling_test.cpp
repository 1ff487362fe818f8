#include "tankside/core/slam/resampling.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <set>

#include <gtest/gtest.h>

#include "tankside/core/slam/particle_random.h"

namespace tankside::core {
namespace {

double sumOfWeights(const std::vector<double>& log_weights) {
  double sum = 0.0;
  for (const double w : log_weights) sum += std::exp(w);
  return sum;
}

std::vector<int> counts(const std::vector<int>& ancestors, std::size_t n) {
  std::vector<int> c(n, 0);
  for (const int a : ancestors) ++c[static_cast<std::size_t>(a)];
  return c;
}

TEST(Resampling, LogSumExpNormalisesWithoutUnderflow) {
  std::vector<double> w = {-10000.0, -10001.0, -10002.0};
  normaliseLogWeights(w);
  EXPECT_NEAR(sumOfWeights(w), 1.0, 1e-12);
  EXPECT_NEAR(w[0] - w[1], 1.0, 1e-9);
}

TEST(Resampling, AllMinusInfinityBecomesUniformWithoutNaN) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> w = {-inf, -inf, -inf, -inf};
  EXPECT_EQ(normaliseLogWeights(w), -inf);
  for (const double v : w) EXPECT_NEAR(v, std::log(0.25), 1e-15);
  std::vector<double> with_nan = {std::nan(""), 0.0, -inf};
  normaliseLogWeights(with_nan);
  EXPECT_NEAR(std::exp(with_nan[1]), 1.0, 1e-15);
  EXPECT_EQ(std::exp(with_nan[0]), 0.0);
  EXPECT_NEAR(effectiveSampleSize(with_nan), 1.0, 1e-12);
}

TEST(Resampling, EffectiveSampleSizeSpansOneToN) {
  std::vector<double> uniform(10, std::log(0.1));
  EXPECT_NEAR(effectiveSampleSize(uniform), 10.0, 1e-9);
  std::vector<double> one = {0.0, -std::numeric_limits<double>::infinity()};
  EXPECT_NEAR(effectiveSampleSize(one), 1.0, 1e-12);
  std::vector<double> half = {std::log(0.5), std::log(0.5), -std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity()};
  EXPECT_NEAR(effectiveSampleSize(half), 2.0, 1e-12);
}

TEST(Resampling, LowVarianceCopiesInProportionToTheWeights) {
  const std::vector<double> w = {std::log(0.5), std::log(0.25), std::log(0.125), std::log(0.125)};
  const std::vector<double> repeated = {w[0], w[1], w[2], w[3], w[0], w[1], w[2], w[3]};
  std::vector<double> eight = repeated;
  normaliseLogWeights(eight);
  for (const double u : {0.0, 0.3, 0.7, 0.999}) {
    // Eight particles: weights 1/4, 1/8, 1/16, 1/16 twice over: exactly 2, 1 and a half each.
    const std::vector<int> ancestors = lowVarianceResample(eight, u);
    ASSERT_EQ(ancestors.size(), 8u);
    EXPECT_TRUE(std::is_sorted(ancestors.begin(), ancestors.end()));
    const std::vector<int> c = counts(ancestors, 8);
    EXPECT_EQ(c[0] + c[4], 4) << u;
    EXPECT_EQ(c[1] + c[5], 2) << u;
    EXPECT_EQ(c[2] + c[3] + c[6] + c[7], 2) << u;
  }
  ParticleRandom random(7, 0, 0);
  std::vector<double> lw(50);
  for (double& v : lw) v = 3.0 * random.normal();
  normaliseLogWeights(lw);
  const std::vector<int> c = counts(lowVarianceResample(lw, random.uniform()), lw.size());
  EXPECT_EQ(std::accumulate(c.begin(), c.end(), 0), 50);
  for (std::size_t i = 0; i < lw.size(); ++i) {
    const double expected = 50.0 * std::exp(lw[i]);
    EXPECT_GE(c[i], std::floor(expected) - 1e-9) << i;
    EXPECT_LE(c[i], std::ceil(expected) + 1e-9) << i;
  }
}

TEST(Resampling, RefusesAnOffsetOutsideTheUnitInterval) {
  EXPECT_THROW(lowVarianceResample({0.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(lowVarianceResample({0.0}, -0.1), std::invalid_argument);
}

TEST(ParticleRandom, StreamsAreReproducibleAndDistinct) {
  ParticleRandom a(42, 3, 5);
  ParticleRandom b(42, 3, 5);
  ParticleRandom c(42, 3, 6);
  ParticleRandom d(42, 4, 5);
  std::set<std::uint64_t> firsts;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t va = a.next();
    EXPECT_EQ(va, b.next());
    firsts.insert(va);
  }
  EXPECT_NE(ParticleRandom(42, 3, 5).next(), c.next());
  EXPECT_NE(ParticleRandom(42, 3, 5).next(), d.next());
  EXPECT_EQ(firsts.size(), 100u);
}

TEST(ParticleRandom, NormalsHaveUnitVarianceAndUniformsStayInside) {
  ParticleRandom random(1, 2, 3);
  double sum = 0.0;
  double sum_squares = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = random.normal();
    sum += x;
    sum_squares += x * x;
    const double u = random.uniform();
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum_squares / n, 1.0, 0.015);
}

TEST(ParticleRandom, CovarianceSquareRootHandlesSingularMatrices) {
  const Eigen::Matrix3d singular = Eigen::Vector3d(0.04, 0.01, 0.0).asDiagonal();
  const Eigen::Matrix3d root = covarianceSqrt(singular);
  EXPECT_TRUE((root * root.transpose()).isApprox(singular, 1e-12));
  Eigen::Matrix2d full;
  full << 0.02, 0.005, 0.005, 0.01;
  const Eigen::Matrix2d root2 = covarianceSqrt(full);
  EXPECT_TRUE((root2 * root2.transpose()).isApprox(full, 1e-12));
  const Eigen::Matrix2d not_finite = Eigen::Matrix2d::Constant(std::nan(""));
  EXPECT_THROW(covarianceSqrt(not_finite), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
