#include "tankside/core/sim/compass_model.h"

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
  CompassOptions options;
  options.bias_rad = 0.03;
  CompassModel compass(options, 7);
  const int n = 20000;
  const Stats s = errorStats(compass, 1.0, 10.0, n);
  const double sigma = degreesToRadians(1.0);
  EXPECT_NEAR(s.mean, 0.03, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(s.sigma, sigma, 0.03 * sigma);
}

TEST(CompassModel, ReadingsAreWrappedAcrossPi) {
  CompassOptions options;
  options.noise_sigma_rad = 0.05;
  CompassModel compass(options, 3);
  for (int i = 0; i < 1000; ++i) {
    const double r = compass.measure(kPi - 0.001, 5.0);
    EXPECT_GT(r, -kPi);
    EXPECT_LE(r, kPi);
  }
}

TEST(CompassModel, DisturbanceGrowsNearWalls) {
  CompassOptions options;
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
  CompassModel a(CompassOptions{}, 5);
  CompassModel b(CompassOptions{}, 5);
  CompassModel c(CompassOptions{}, 6);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double ra = a.measure(0.5, 1.0);
    EXPECT_EQ(ra, b.measure(0.5, 1.0));
    differs = differs || ra != c.measure(0.5, 1.0);
  }
  EXPECT_TRUE(differs);
}

TEST(CompassModel, RefusesBadOptions) {
  CompassOptions options;
  options.rate_hz = 0.0;
  EXPECT_THROW(CompassModel(options, 1), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
