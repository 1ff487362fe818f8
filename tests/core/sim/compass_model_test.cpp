#include "tankside/core/sim/compass_model.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tankside/core/model/angle.h"

namespace tankside::core {
namespace {

struct Stats {
  double mean = 0.0;
  double sigma = 0.0;
};

Stats errorStats(CompassModel& compass, double heading, double wall_distance, int n) {
  std::vector<double> errors;
  for (int i = 0; i < n; ++i) errors.push_back(wrapAngle(compass.measure(heading, wall_distance) - heading));
  Stats s;
  for (double e : errors) s.mean += e;
  s.mean /= n;
  for (double e : errors) s.sigma += (e - s.mean) * (e - s.mean);
  s.sigma = std::sqrt(s.sigma / (n - 1));
  return s;
}

TEST(CompassModel, NoiseHasTheConfiguredBiasAndSigma) {
  CompassOptions options = CompassOptions::clean();
  options.bias_rad = 0.03;
  CompassModel compass(options, 7);
  const int n = 20000;
  const Stats s = errorStats(compass, 1.0, 10.0, n);
  const double sigma = degreesToRadians(1.0);
  EXPECT_NEAR(s.mean, 0.03, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(s.sigma, sigma, 0.03 * sigma);
}

TEST(CompassModel, ReadingsAreWrappedAcrossPi) {
  CompassOptions options = CompassOptions::clean();
  options.noise_sigma_rad = 0.05;
  CompassModel compass(options, 3);
  for (int i = 0; i < 1000; ++i) {
    const double r = compass.measure(kPi - 0.001, 5.0);
    EXPECT_GT(r, -kPi);
    EXPECT_LE(r, kPi);
  }
}

TEST(CompassModel, DisturbanceGrowsNearWalls) {
  CompassOptions options = CompassOptions::clean();
  options.noise_sigma_rad = 0.0;
  options.wall_disturbance_rad = 0.2;
  options.disturbance_range_m = 0.5;
  CompassModel compass(options, 11);
  double far = 0.0;
  double near = 0.0;
  for (double heading = -3.0; heading < 3.0; heading += 0.1) {
    far = std::max(far, std::abs(wrapAngle(compass.measure(heading, 5.0) - heading)));
    near = std::max(near, std::abs(wrapAngle(compass.measure(heading, 0.05) - heading)));
  }
  EXPECT_LT(far, 0.2 * std::exp(-10.0) + 1e-12);
  EXPECT_GT(near, 0.15);
  EXPECT_LE(near, 0.2);
}

TEST(CompassModel, SameSeedSameReadings) {
  CompassModel a(CompassOptions::clean(), 5);
  CompassModel b(CompassOptions::clean(), 5);
  CompassModel c(CompassOptions::clean(), 6);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double ra = a.measure(0.5, 1.0);
    EXPECT_EQ(ra, b.measure(0.5, 1.0));
    differs = differs || ra != c.measure(0.5, 1.0);
  }
  EXPECT_TRUE(differs);
}

TEST(CompassModel, RefusesBadOptions) {
  CompassOptions options = CompassOptions::clean();
  options.rate_hz = 0.0;
  EXPECT_THROW(CompassModel(options, 1), std::invalid_argument);
}

TEST(CompassModel, DeviationIsAFunctionOfTheHeadingWithTheConfiguredAmplitude) {
  CompassOptions options = CompassOptions::clean();
  options.noise_sigma_rad = 0.0;
  options.hard_iron_rad = 0.07;
  CompassModel compass(options, 3);
  // Once per turn: the error at opposite headings is opposite, and its largest value over a
  // turn is the amplitude.
  double largest = 0.0;
  for (int i = 0; i < 360; ++i) {
    const double heading = wrapAngle(degreesToRadians(i));
    const double error = wrapAngle(compass.measure(heading, 10.0) - heading);
    const double opposite = wrapAngle(heading + kPi);
    const double error_opposite = wrapAngle(compass.measure(opposite, 10.0) - opposite);
    EXPECT_NEAR(error, -error_opposite, 1e-12) << i;
    largest = std::max(largest, std::abs(error));
  }
  EXPECT_NEAR(largest, 0.07, 1e-4);
  // The same heading twice gives the same error: a deviation, not noise.
  EXPECT_DOUBLE_EQ(compass.measure(0.5, 10.0), compass.measure(0.5, 10.0));
}

TEST(CompassModel, WanderingBiasHasItsSigmaAndHoldsOverItsCorrelationTime) {
  CompassOptions options = CompassOptions::clean();
  options.noise_sigma_rad = 0.0;
  options.bias_walk_sigma_rad = 0.02;
  options.bias_walk_time_s = 10.0;
  options.rate_hz = 20.0;
  CompassModel compass(options, 11);
  std::vector<double> bias;
  for (int i = 0; i < 200000; ++i) bias.push_back(compass.measure(0.0, 10.0));
  double mean = 0.0;
  for (double b : bias) mean += b;
  mean /= static_cast<double>(bias.size());
  double variance = 0.0;
  double lag_one_second = 0.0;
  for (std::size_t i = 0; i < bias.size(); ++i) {
    variance += (bias[i] - mean) * (bias[i] - mean);
    if (i >= 20) lag_one_second += (bias[i] - mean) * (bias[i - 20] - mean);
  }
  variance /= static_cast<double>(bias.size());
  lag_one_second /= static_cast<double>(bias.size() - 20);
  // 10 000 s of a 10 s process: about 500 independent stretches.
  EXPECT_NEAR(std::sqrt(variance), 0.02, 0.002);
  EXPECT_NEAR(lag_one_second / variance, std::exp(-0.1), 0.03);
}

TEST(CompassModel, CleanOptionsHaveNoDeviationBiasWalkOrLatency) {
  const CompassOptions clean = CompassOptions::clean();
  EXPECT_EQ(clean.hard_iron_rad, 0.0);
  EXPECT_EQ(clean.soft_iron_rad, 0.0);
  EXPECT_EQ(clean.bias_walk_sigma_rad, 0.0);
  EXPECT_EQ(clean.latency_s, 0.0);
  const CompassOptions real;
  EXPECT_GT(real.hard_iron_rad, degreesToRadians(2.0)) << "several degrees of deviation by default";
}

}  // namespace
}  // namespace tankside::core
