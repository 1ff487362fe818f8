#include "tankside/core/features/line_fit.h"

#include <cmath>
#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "tankside/core/model/angle.h"

namespace tankside::core {
namespace {

TEST(LineFit, VerticalAndHorizontalWallsAreFittedOrthogonally) {
  // x = 2: a y-on-x regression would fail here outright.
  const auto vertical = fitLine({{2.0, -1.0}, {2.0, 0.0}, {2.0, 0.5}, {2.0, 1.0}});
  ASSERT_TRUE(vertical.has_value());
  EXPECT_NEAR(vertical->alpha_rad, 0.0, 1e-12);
  EXPECT_NEAR(vertical->r_m, 2.0, 1e-12);
  EXPECT_NEAR(vertical->rms_residual_m, 0.0, 1e-12);

  const auto below = fitLine({{-1.0, -1.5}, {0.0, -1.5}, {2.0, -1.5}});
  ASSERT_TRUE(below.has_value());
  EXPECT_NEAR(below->alpha_rad, -kPi / 2, 1e-12);
  EXPECT_NEAR(below->r_m, 1.5, 1e-12);
  EXPECT_NEAR(below->signedDistance({0.0, -2.0}), 0.5, 1e-12);
  EXPECT_TRUE(below->project({0.3, 0.0}).isApprox(Eigen::Vector2d(0.3, -1.5)));
}

TEST(LineFit, SymmetricNoiseGivesTheOrthogonalFit) {
  // Pairs of points 1 cm either side of y = x + 1 (normal angle 3pi/4, r = 1/sqrt(2)).
  std::vector<Eigen::Vector2d> points;
  const Eigen::Vector2d n(-std::sqrt(0.5), std::sqrt(0.5));
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector2d on(0.2 * i, 0.2 * i + 1.0);
    points.push_back(on + 0.01 * n);
    points.push_back(on - 0.01 * n);
  }
  const auto fit = fitLine(points);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->alpha_rad, 3 * kPi / 4, 1e-9);
  EXPECT_NEAR(fit->r_m, std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(fit->rms_residual_m, 0.01, 1e-9);
}

TEST(LineFit, RefusesTooFewOrCoincidentPoints) {
  EXPECT_FALSE(fitLine({}).has_value());
  EXPECT_FALSE(fitLine({{1.0, 1.0}}).has_value());
  EXPECT_FALSE(fitLine({{1.0, 1.0}, {1.0, 1.0}, {1.0, 1.0}}).has_value());
}

TEST(LineFit, CovarianceMatchesMonteCarlo) {
  // A wall at x = 2 seen by 15 readings with 2 cm range and 5 mrad bearing noise.
  const double range_sigma = 0.02;
  const double bearing_sigma = 0.005;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  const int trials = 3000;
  Eigen::Matrix2d sample = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d predicted = Eigen::Matrix2d::Zero();
  double nees = 0.0;
  for (int k = 0; k < trials; ++k) {
    std::vector<Eigen::Vector2d> points;
    std::vector<Eigen::Matrix2d> covariances;
    for (int i = 0; i < 15; ++i) {
      const double bearing = -0.5 + i * (1.0 / 14.0);
      const double true_bearing = bearing + bearing_sigma * unit(rng);
      const double range = 2.0 / std::cos(true_bearing) + range_sigma * unit(rng);
      points.emplace_back(range * std::cos(bearing), range * std::sin(bearing));
      covariances.push_back(polarPointCovariance(range, bearing, range_sigma, bearing_sigma));
    }
    const auto fit = fitLine(points);
    ASSERT_TRUE(fit.has_value());
    const Eigen::Matrix2d cov = lineCovariance(*fit, points, covariances);
    const Eigen::Vector2d error(wrapAngle(fit->alpha_rad), fit->r_m - 2.0);
    sample += error * error.transpose() / trials;
    predicted += cov / trials;
    nees += error.dot(cov.inverse() * error) / trials;
  }
  EXPECT_NEAR(sample(0, 0), predicted(0, 0), 0.1 * predicted(0, 0));
  EXPECT_NEAR(sample(1, 1), predicted(1, 1), 0.1 * predicted(1, 1));
  EXPECT_NEAR(nees, 2.0, 0.2);
}

TEST(LineFit, PolarPointCovarianceIsRangeAlongTheBeam) {
  const Eigen::Matrix2d cov = polarPointCovariance(2.0, kPi / 2, 0.1, 0.01);
  EXPECT_NEAR(cov(0, 0), std::pow(2.0 * 0.01, 2), 1e-12);  // across the beam (x)
  EXPECT_NEAR(cov(1, 1), 0.01, 1e-12);                     // along the beam (y)
  EXPECT_NEAR(cov(0, 1), 0.0, 1e-12);
}

}  // namespace
}  // namespace tankside::core
