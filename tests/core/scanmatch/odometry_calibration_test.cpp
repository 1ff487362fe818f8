#include "tankside/core/scanmatch/odometry_calibration.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "tankside/core/scanmatch/scan_matcher.h"

namespace tankside::core {
namespace {

// A robot whose odometry is `odometry_scale` times as noisy (in sigma) as its model says, and
// scans that tell the motion with covariance data_covariance: every step gives the raw
// odometry, the prior the calibration hands out, and the match as the information-weighted
// mean of the prior and the scans' own estimate.
OdometryCalibrationOptions withTranslation() {
  OdometryCalibrationOptions options;
  options.translation = true;
  return options;
}

struct Simulated {
  explicit Simulated(OdometryCalibrationOptions options = withTranslation()) : calibration(options) {}
  OdometryCalibration calibration;
  int outlier_every = 0;  // every n-th match's scans are 20 sigma off (a wrong pairing)
  double heading_bias_rad = 0.0;  // added to every odometry heading increment
  double data_scale = 1.0;        // the scans' real noise against the information they claim

  void run(double odometry_scale, int steps, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> unit(0.0, 1.0);
    const Eigen::Matrix3d model = Eigen::Vector3d(0.04 * 0.04, 0.02 * 0.02, 0.05 * 0.05).asDiagonal();
    const Eigen::Matrix3d data = Eigen::Vector3d(0.01 * 0.01, 0.005 * 0.005, 0.004 * 0.004).asDiagonal();
    const Eigen::Matrix3d model_root = model.llt().matrixL();
    const Eigen::Matrix3d data_root = data.llt().matrixL();
    for (int k = 0; k < steps; ++k) {
      const Eigen::Vector3d truth(1.0, 0.02 * unit(rng), 0.1 * unit(rng));
      const Eigen::Vector3d w(unit(rng), unit(rng), unit(rng));
      const Eigen::Vector3d v(unit(rng), unit(rng), unit(rng));
      PoseIncrement raw{Pose2::fromVector(truth + odometry_scale * model_root * w), model};
      raw.delta = Pose2(raw.delta.x(), raw.delta.y(), raw.delta.theta() + heading_bias_rad);
      Eigen::Vector3d scans = truth + data_scale * data_root * v;
      if (outlier_every > 0 && k % outlier_every == 0) scans += 20.0 * data_root * Eigen::Vector3d(1.0, -1.0, 1.0);
      const PoseIncrement prior = calibration.calibrated(raw);
      const Eigen::Matrix3d prior_information = prior.covariance.inverse();
      const Eigen::Matrix3d data_information = data.inverse();
      const Eigen::Matrix3d posterior = (prior_information + data_information).inverse();
      ScanMatch match;
      match.status = ScanMatchStatus::kMatched;
      match.data_information = data_information;
      match.increment.delta =
          Pose2::fromVector(posterior * (prior_information * raw.delta.vector() + data_information * scans));
      match.increment.covariance = posterior;
      // The gradient of the scans' cost 0.5 (x - scans)^T H (x - scans) at the match.
      match.data_gradient = data_information * (match.increment.delta.vector() - scans);
      match.prior_covariance = prior.covariance;
      calibration.add(raw, match);
    }
  }
};

TEST(OdometryCalibration, StartsAtTheModel) {
  OdometryCalibration calibration;
  EXPECT_EQ(calibration.headingScale(), 1.0);
  EXPECT_EQ(calibration.translationScale(), 1.0);
  const PoseIncrement odometry{Pose2(1.0, 0.0, 0.1), Eigen::Matrix3d::Identity() * 0.01};
  EXPECT_TRUE(calibration.calibrated(odometry).covariance.isApprox(odometry.covariance));
}

TEST(OdometryCalibration, MeasuresAnOdometryBetterThanItsModel) {
  Simulated s;
  s.run(0.2, 200, 7);
  EXPECT_NEAR(s.calibration.headingScale(), 0.2, 0.06);
  EXPECT_NEAR(s.calibration.translationScale(), 0.2, 0.06);
  EXPECT_EQ(s.calibration.headingSamples(), 200);
}

TEST(OdometryCalibration, KeepsAnOdometryAsGoodAsItsModel) {
  Simulated s;
  s.run(1.0, 200, 8);
  EXPECT_NEAR(s.calibration.headingScale(), 1.0, 0.3);
  EXPECT_NEAR(s.calibration.translationScale(), 1.0, 0.3);
}

TEST(OdometryCalibration, MeasuresAnOdometryWorseThanItsModel) {
  Simulated s;
  s.run(3.0, 200, 9);
  EXPECT_NEAR(s.calibration.headingScale(), 3.0, 0.9);
  EXPECT_NEAR(s.calibration.translationScale(), 3.0, 0.9);
}

TEST(OdometryCalibration, AWrongMatchInTenDoesNotDecideTheScale) {
  Simulated s;
  s.outlier_every = 10;
  s.run(0.2, 200, 10);
  EXPECT_NEAR(s.calibration.headingScale(), 0.2, 0.1);
  EXPECT_NEAR(s.calibration.translationScale(), 0.2, 0.1);
}

TEST(OdometryCalibration, TheTranslationIsLeftToTheModelUnlessAsked) {
  Simulated s{OdometryCalibrationOptions{}};
  s.run(0.2, 300, 11);
  EXPECT_NEAR(s.calibration.headingScale(), 0.2, 0.06);
  EXPECT_EQ(s.calibration.translationScale(), 1.0);
  const PoseIncrement odometry{Pose2(1.0, 0.0, 0.1), Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal()};
  const Eigen::Matrix3d prior = s.calibration.calibrated(odometry).covariance;
  EXPECT_NEAR(prior(0, 0), 0.01, 1e-12);
  EXPECT_NEAR(prior(2, 2), 0.0025 * s.calibration.headingScale() * s.calibration.headingScale(), 1e-12);
}

TEST(OdometryCalibration, PlausibilityIsNeverNarrowerThanTheModel) {
  const PoseIncrement odometry{Pose2(1.0, 0.0, 0.1), Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal()};
  Simulated better;
  better.run(0.2, 200, 12);
  ASSERT_LT(better.calibration.headingScale(), 0.5);
  EXPECT_TRUE(better.calibration.plausibility(odometry).isApprox(odometry.covariance));
  Simulated worse;
  worse.run(3.0, 200, 13);
  ASSERT_GT(worse.calibration.headingScale(), 2.0);
  const Eigen::Matrix3d wide = worse.calibration.plausibility(odometry);
  EXPECT_NEAR(wide(2, 2), 0.0025 * worse.calibration.headingScale() * worse.calibration.headingScale(), 1e-12);
  EXPECT_GT(wide(0, 0), 0.01 * 4.0);
}

TEST(OdometryCalibration, IsNeverFinerThanTheScansCanTell) {
  // An odometry at a fiftieth of its model in heading (0.001 rad of the model's 0.05) and
  // scans that claim 0.004 rad but are ten times better: the disagreements are all below the
  // scans' claimed noise, which explains them alone, and the likelihood runs to the smallest
  // scale allowed (0.01 here). The scans cannot tell the odometry finer than themselves: the
  // floor is the ratio of their variance to the model's, a scale of 0.004 / 0.05 = 0.08.
  OdometryCalibrationOptions options = withTranslation();
  options.min_scale = 0.01;
  Simulated s(options);
  s.data_scale = 0.1;
  s.run(0.02, 200, 17);
  EXPECT_NEAR(s.calibration.headingScale(), 0.08, 0.004);
}

TEST(OdometryCalibration, ABiasedHeadingIsNotTrustedBeyondItsModel) {
  // Noise at a fifth of the model, and 0.03 rad the same way on every increment (a heading
  // drift per metre): as noise it would be a scale of about 0.65; as a bias it is 1.
  Simulated biased;
  biased.heading_bias_rad = 0.03;
  biased.run(0.2, 200, 18);
  EXPECT_TRUE(biased.calibration.headingBiased());
  EXPECT_GE(biased.calibration.headingScale(), 1.0);
  Simulated unbiased;
  unbiased.run(0.2, 200, 18);
  EXPECT_FALSE(unbiased.calibration.headingBiased());
  EXPECT_NEAR(unbiased.calibration.headingScale(), 0.2, 0.06);
}

TEST(OdometryCalibration, RefusedMatchesAddNothing) {
  OdometryCalibration calibration;
  const PoseIncrement odometry{Pose2(1.0, 0.0, 0.1), Eigen::Matrix3d::Identity() * 0.01};
  ScanMatch refused;
  refused.status = ScanMatchStatus::kFarFromOdometry;
  refused.data_information = Eigen::Matrix3d::Identity() * 1e6;
  for (int k = 0; k < 100; ++k) calibration.add(odometry, refused);
  EXPECT_EQ(calibration.headingSamples(), 0);
  EXPECT_EQ(calibration.headingScale(), 1.0);
}

TEST(OdometryCalibration, RefusesBadOptions) {
  OdometryCalibrationOptions options;
  options.min_samples = options.window + 1;
  EXPECT_THROW(OdometryCalibration{options}, std::invalid_argument);
  options = {};
  options.min_scale = 0.0;
  EXPECT_THROW(OdometryCalibration{options}, std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
