#include <random>

#include <gtest/gtest.h>

#include "jacobian_check.h"
#include "tankside/core/slam/motion_model.h"
#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::core {
namespace {

using testing::numericJacobian;

TEST(RangeBearingModel, MatchesGeometry) {
  const Pose2 pose(1.0, 2.0, kPi / 2);
  const Eigen::Vector2d z = predictRangeBearing(pose, {1.0, 5.0});
  EXPECT_NEAR(z.x(), 3.0, 1e-12);
  EXPECT_NEAR(z.y(), 0.0, 1e-12);  // straight ahead
  const Eigen::Vector2d left = predictRangeBearing(pose, {-1.0, 2.0});
  EXPECT_NEAR(left.y(), kPi / 2, 1e-12);
  EXPECT_TRUE(landmarkFromRangeBearing(pose, z).isApprox(Eigen::Vector2d(1.0, 5.0), 1e-12));
}

TEST(RangeBearingModel, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int i = 0; i < 100; ++i) {
    const Pose2 pose(u(rng), u(rng), u(rng));
    const Eigen::Vector2d m(u(rng) + 5.0, u(rng));
    Eigen::Matrix<double, 2, 3> Hp;
    Eigen::Matrix2d Hl;
    const Eigen::Vector2d z = predictRangeBearing(pose, m, &Hp, &Hl);
    const auto num_p = numericJacobian<2, 3>(
        [&](const Eigen::Vector3d& v) { return predictRangeBearing(Pose2::fromVector(v), m); }, pose.vector(), {1});
    const auto num_l = numericJacobian<2, 2>(
        [&](const Eigen::Vector2d& v) { return predictRangeBearing(pose, v); }, m, {1});
    EXPECT_TRUE(Hp.isApprox(num_p, 1e-5)) << Hp << "\nvs\n" << num_p;
    EXPECT_TRUE(Hl.isApprox(num_l, 1e-5)) << Hl << "\nvs\n" << num_l;

    Eigen::Matrix<double, 2, 3> Fp;
    Eigen::Matrix2d Fz;
    landmarkFromRangeBearing(pose, z, &Fp, &Fz);
    const auto num_fp = numericJacobian<2, 3>(
        [&](const Eigen::Vector3d& v) { return landmarkFromRangeBearing(Pose2::fromVector(v), z); }, pose.vector());
    const auto num_fz = numericJacobian<2, 2>(
        [&](const Eigen::Vector2d& v) { return landmarkFromRangeBearing(pose, v); }, z);
    EXPECT_TRUE(Fp.isApprox(num_fp, 1e-5));
    EXPECT_TRUE(Fz.isApprox(num_fz, 1e-5));
  }
}

TEST(MotionModel, VelocityArcIsExact) {
  const OdometryNoise noise;
  // A quarter circle of radius 2 m at 0.5 m/s.
  const double w = 0.25;
  const double dt = (kPi / 2) / w;
  const PoseIncrement inc = incrementFromVelocity(0.5, w, dt, noise);
  EXPECT_NEAR(inc.delta.x(), 2.0, 1e-9);
  EXPECT_NEAR(inc.delta.y(), 2.0, 1e-9);
  EXPECT_NEAR(inc.delta.theta(), kPi / 2, 1e-12);
  const PoseIncrement straight = incrementFromVelocity(0.5, 0.0, 2.0, noise);
  EXPECT_NEAR(straight.delta.x(), 1.0, 1e-12);
  EXPECT_NEAR(straight.delta.y(), 0.0, 1e-12);
}

TEST(MotionModel, SplittingTheMotionKeepsItsUncertainty) {
  // The same 2 m drive reported as 1 increment or 200 must end with the same covariance.
  const OdometryNoise noise;
  Eigen::Matrix3d one_R;
  predictPose(Pose2(), incrementFromVelocity(0.5, 0.0, 4.0, noise), nullptr, &one_R);
  Pose2 pose;
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 200; ++i) {
    Eigen::Matrix3d G;
    Eigen::Matrix3d R;
    pose = predictPose(pose, incrementFromVelocity(0.5, 0.0, 0.02, noise), &G, &R);
    P = G * P * G.transpose() + R;
  }
  EXPECT_NEAR(pose.x(), 2.0, 1e-9);
  EXPECT_NEAR(P(0, 0), one_R(0, 0), 0.02 * one_R(0, 0));
  EXPECT_NEAR(P(2, 2), one_R(2, 2), 0.02 * one_R(2, 2));
  EXPECT_GT(P(1, 1), one_R(1, 1)) << "heading noise integrated along the path widens the track";
}

TEST(MotionModel, VelocityChangeCovarianceIsTheErrorOfItsTiming) {
  // A change from 0.5 m/s straight to 0.3 m/s turning at 1 rad/s, nominally at the start of a
  // 1 s increment, really delta ~ N(0, sigma) later (or earlier). The error it leaves, in the
  // body axes at the change, must have the model's covariance.
  const OdometryNoise noise;
  const double sigma = 0.05;
  const double v0 = 0.5, w0 = 0.0, v1 = 0.3, w1 = 1.0, T = 1.0;
  const Pose2 nominal = incrementFromVelocity(v1, w1, T, noise).delta;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> timing(0.0, sigma);
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double d = timing(rng);
    // Late by d > 0: the old velocity for d more seconds, then the new one for T - d. Early by
    // -d: the new velocity from -d seconds before the start (the first part is the inverse
    // of driving the old one backwards).
    const Pose2 actual = d >= 0.0 ? incrementFromVelocity(v0, w0, d, noise).delta *
                                        incrementFromVelocity(v1, w1, T - d, noise).delta
                                  : incrementFromVelocity(v0, w0, -d, noise).delta.inverse() *
                                        incrementFromVelocity(v1, w1, T - d, noise).delta;
    const Eigen::Vector3d e = (actual * nominal.inverse()).vector();
    sample += e * e.transpose() / n;
  }
  const Eigen::Matrix3d model = velocityChangeCovariance(v0, w0, v1, w1, sigma);
  EXPECT_NEAR(model(0, 0), (0.2 * sigma) * (0.2 * sigma), 1e-15);
  EXPECT_NEAR(model(2, 2), sigma * sigma, 1e-15);
  EXPECT_NEAR(model(0, 2), -0.2 * sigma * sigma, 1e-15);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(sample(r, c), model(r, c), 0.05 * model(2, 2)) << r << "," << c << "\n" << sample;
    }
  }
  EXPECT_TRUE(velocityChangeCovariance(0.4, -0.2, 0.4, -0.2, sigma).isZero()) << "no change, no error";
}

TEST(MotionModel, LagErrorsMoveIntoTheFirstIncrementsAxes) {
  // A small perturbation after `first` equals perturbationAtStart() before it, to first order,
  // and composing increments adds their lag errors that way.
  const Pose2 first(0.5, 0.2, 0.7);
  const Pose2 second(-0.3, 0.4, -1.1);
  const Eigen::Vector3d e = 1e-5 * Eigen::Vector3d(1.0, -2.0, 3.0);
  const Eigen::Vector3d e_start = perturbationAtStart(first, e);
  const Pose2 after = first * Pose2(e.x(), e.y(), e.z()) * second;
  const Pose2 before = Pose2(e_start.x(), e_start.y(), e_start.z()) * first * second;
  EXPECT_NEAR(after.x(), before.x(), 1e-9);
  EXPECT_NEAR(after.y(), before.y(), 1e-9);
  EXPECT_NEAR(after.theta(), before.theta(), 1e-12);
  EXPECT_GT((e_start - e).norm(), 1e-6) << "the axes do change";

  PoseIncrement a{first, Eigen::Matrix3d::Identity() * 1e-4, Eigen::Vector3d(0.1, 0.0, 0.5)};
  PoseIncrement b{second, Eigen::Matrix3d::Identity() * 1e-4, Eigen::Vector3d(-0.2, 0.0, 0.3)};
  const PoseIncrement ab = composeIncrements(a, b);
  EXPECT_TRUE(ab.lag_error_per_s.isApprox(a.lag_error_per_s + perturbationAtStart(first, b.lag_error_per_s)));
  EXPECT_NEAR(velocityChangeLagError(0.5, 0.1, 0.3, -0.4).z(), 0.5, 1e-15);
}

TEST(MotionModel, PredictJacobiansMatchFiniteDifferences) {
  const OdometryNoise noise;
  const PoseIncrement inc = incrementFromDelta(Pose2(0.3, -0.1, 0.2), 0.5, noise);
  const Pose2 pose(1.0, -2.0, 2.9);
  Eigen::Matrix3d G;
  predictPose(pose, inc, &G);
  const auto num = numericJacobian<3, 3>(
      [&](const Eigen::Vector3d& v) { return predictPose(Pose2::fromVector(v), inc).vector(); }, pose.vector(), {2});
  EXPECT_TRUE(G.isApprox(num, 1e-6)) << G << "\nvs\n" << num;
}

TEST(MotionModel, AbsoluteHeadingFollowsTheSeedsOdometryEquations) {
  const Pose2 pose(1.0, 1.0, 0.3);
  Eigen::Matrix3d G;
  Eigen::Matrix3d R;
  const Pose2 moved = predictWithAbsoluteHeading(pose, {0.1, 0.0}, Eigen::Matrix2d::Identity() * 1e-4,
                                                 kPi / 2, 0.01, &G, &R);
  EXPECT_NEAR(moved.x(), 1.0, 1e-12);
  EXPECT_NEAR(moved.y(), 1.1, 1e-12);
  EXPECT_NEAR(moved.theta(), kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(G(2, 2), 0.0) << "the previous heading does not carry over";
  EXPECT_NEAR(R(2, 2), 1e-4, 1e-12);
  // The position uncertainty includes the heading's lever arm on the translation.
  EXPECT_GT(R(0, 0), 1e-4);
}

TEST(MotionModel, VisualOdometryWithATurnTakesItsTranslationIntoTheStartsAxes) {
  OdometryNoise noise;
  noise.vo_scale_per_sqrt_m = 0.0;  // the measured covariance alone, to follow it through
  // Measured in the end's axes: 2 cm forward after turning 0.3 rad left.
  const Eigen::Vector2d delta(0.02, 0.001);
  Eigen::Matrix2d translation_covariance;
  translation_covariance << 4e-8, 1e-9, 1e-9, 9e-8;
  const double turn = 0.3;
  const double turn_variance = 2.5e-7;
  const PoseIncrement inc = incrementFromVisualOdometry(delta, translation_covariance, turn, turn_variance, 0.033, noise);
  EXPECT_NEAR(inc.delta.theta(), turn, 1e-15);
  const Eigen::Vector2d expected = Pose2(0.0, 0.0, turn).rotation() * delta;
  EXPECT_NEAR(inc.delta.x(), expected.x(), 1e-15);
  EXPECT_NEAR(inc.delta.y(), expected.y(), 1e-15);
  // The measured covariance carried through (delta, turn) -> (R(turn) delta, turn).
  const auto J = numericJacobian<3, 3>(
      [&](const Eigen::Vector3d& v) {
        return incrementFromVisualOdometry(v.head<2>(), translation_covariance, v.z(), turn_variance, 0.033, noise)
            .delta.vector();
      },
      Eigen::Vector3d(delta.x(), delta.y(), turn), {2});
  Eigen::Matrix3d measured = Eigen::Matrix3d::Zero();
  measured.topLeftCorner<2, 2>() = translation_covariance;
  measured(2, 2) = turn_variance;
  const Eigen::Matrix3d expected_covariance = J * measured * J.transpose();
  EXPECT_TRUE(inc.covariance.isApprox(expected_covariance, 1e-6)) << inc.covariance << "\nvs\n" << expected_covariance;
  EXPECT_NEAR(inc.covariance(2, 2), turn_variance, 1e-18);
  // Without variances of its own the increment takes the model's, which grows with the turn.
  const PoseIncrement bare = incrementFromVisualOdometry(delta, Eigen::Matrix2d::Zero(), turn, 0.0, 0.033, noise);
  const PoseIncrement straight = incrementFromVisualOdometry(delta, Eigen::Matrix2d::Zero(), 0.0, 0.0, 0.033, noise);
  EXPECT_GT(bare.covariance(2, 2), straight.covariance(2, 2));
  EXPECT_GT(straight.covariance(0, 0), 0.0);
}

TEST(MotionModel, RefusesNegativeNoise) {
  OdometryNoise noise;
  noise.rotation_per_sqrt_s = -0.1;
  EXPECT_THROW(noise.check(), std::invalid_argument);
}

TEST(MotionModel, VisualOdometryScaleErrorLiesAlongTheMotionAndGrowsWithDistance) {
  OdometryNoise noise;
  noise.vo_scale_per_sqrt_m = 0.1;
  const Eigen::Matrix2d measured = Eigen::Vector2d(1e-8, 2e-8).asDiagonal();
  // 3 mm forward and 4 mm left: 5 mm along (0.6, 0.8).
  const Eigen::Vector2d delta(0.003, 0.004);
  const PoseIncrement inc = incrementFromTranslation(delta, measured, 0.033, noise);
  const Eigen::Vector2d along(0.6, 0.8);
  const Eigen::Vector2d across(-0.8, 0.6);
  const Eigen::Matrix2d added = inc.covariance.topLeftCorner<2, 2>() - measured;
  EXPECT_NEAR(along.dot(added * along), 0.01 * 0.005, 1e-15);
  EXPECT_NEAR(across.dot(added * across), 0.0, 1e-15);
  // The same along the turn-carrying path, in the end's axes.
  const PoseIncrement straight = incrementFromVisualOdometry(delta, measured, 0.0, 1e-8, 0.033, noise);
  EXPECT_NEAR(along.dot((straight.covariance.topLeftCorner<2, 2>() - measured) * along), 0.01 * 0.005, 1e-15);
  // A random walk: a hundred increments give the variance of one increment a hundred times as
  // long, whatever the frame rate.
  PoseIncrement sum = incrementFromTranslation(delta, measured, 0.033, noise);
  for (int i = 1; i < 100; ++i) sum = composeIncrements(sum, incrementFromTranslation(delta, measured, 0.033, noise));
  EXPECT_NEAR(along.dot(sum.covariance.topLeftCorner<2, 2>() * along) - 100.0 * along.dot(measured * along),
              0.01 * 0.5, 1e-9);
  // Without a measured covariance the model's own translation noise stands, unchanged.
  const PoseIncrement bare = incrementFromTranslation(delta, Eigen::Matrix2d::Zero(), 0.033, noise);
  noise.vo_scale_per_sqrt_m = 0.0;
  EXPECT_TRUE(bare.covariance.isApprox(incrementFromTranslation(delta, Eigen::Matrix2d::Zero(), 0.033, noise).covariance));
}

}  // namespace
}  // namespace tankside::core
