#include "tankside/core/model/pose2.h"

#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "tankside/core/model/angle.h"

namespace tankside::core {
namespace {

// Central differences of f at x; angular output components (listed in `angular_rows`) are
// differenced through wrapAngle so a result near +-pi does not produce a 2*pi jump.
template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> numericJacobian(
    const std::function<Eigen::Matrix<double, Rows, 1>(const Eigen::Matrix<double, Cols, 1>&)>& f,
    const Eigen::Matrix<double, Cols, 1>& x, std::vector<int> angular_rows = {}) {
  constexpr double kStep = 1e-6;
  Eigen::Matrix<double, Rows, Cols> jacobian;
  for (int c = 0; c < Cols; ++c) {
    Eigen::Matrix<double, Cols, 1> plus = x;
    Eigen::Matrix<double, Cols, 1> minus = x;
    plus(c) += kStep;
    minus(c) -= kStep;
    Eigen::Matrix<double, Rows, 1> diff = f(plus) - f(minus);
    for (const int r : angular_rows) diff(r) = wrapAngle(diff(r));
    jacobian.col(c) = diff / (2.0 * kStep);
  }
  return jacobian;
}

class Pose2Random : public ::testing::Test {
 protected:
  Pose2 randomPose() {
    std::uniform_real_distribution<double> xy(-5.0, 5.0);
    std::uniform_real_distribution<double> th(-kPi, kPi);
    return Pose2(xy(rng_), xy(rng_), th(rng_));
  }
  Eigen::Vector2d randomPoint() {
    std::uniform_real_distribution<double> xy(-5.0, 5.0);
    return {xy(rng_), xy(rng_)};
  }
  std::mt19937 rng_{20261212};
};

TEST(Pose2, HeadingIsWrappedAtConstruction) {
  EXPECT_NEAR(Pose2(0, 0, 3.0 * kPi).theta(), kPi, 1e-12);
  EXPECT_NEAR(Pose2(0, 0, -kPi).theta(), kPi, 1e-12);
  EXPECT_NEAR(Pose2(0, 0, -0.5 - 2.0 * kPi).theta(), -0.5, 1e-12);
}

TEST(Pose2, RefusesNonFiniteComponents) {
  EXPECT_THROW(Pose2(std::nan(""), 0, 0), std::invalid_argument);
  EXPECT_THROW(Pose2(0, INFINITY, 0), std::invalid_argument);
  EXPECT_THROW(Pose2(0, 0, -INFINITY), std::invalid_argument);
}

TEST(Pose2, ComposeMatchesHandComputedExample) {
  // Drive 1 m forward while facing +y, then 2 m forward after turning left by 90 degrees.
  const Pose2 world_from_a(1.0, 2.0, kPi / 2);
  const Pose2 a_from_b(2.0, 0.0, kPi / 2);
  const Pose2 world_from_b = world_from_a * a_from_b;
  EXPECT_NEAR(world_from_b.x(), 1.0, 1e-12);
  EXPECT_NEAR(world_from_b.y(), 4.0, 1e-12);
  EXPECT_NEAR(world_from_b.theta(), kPi, 1e-12);
}

TEST_F(Pose2Random, InverseComposesToIdentity) {
  for (int i = 0; i < 100; ++i) {
    const Pose2 p = randomPose();
    EXPECT_TRUE((p * p.inverse()).isApprox(Pose2(), 1e-12));
    EXPECT_TRUE((p.inverse() * p).isApprox(Pose2(), 1e-12));
  }
}

TEST_F(Pose2Random, BetweenIsInverseThenCompose) {
  for (int i = 0; i < 100; ++i) {
    const Pose2 a = randomPose();
    const Pose2 b = randomPose();
    EXPECT_TRUE(a.between(b).isApprox(a.inverse() * b, 1e-12));
    EXPECT_TRUE((a * a.between(b)).isApprox(b, 1e-12));
  }
}

TEST_F(Pose2Random, TransformToUndoesTransformFrom) {
  for (int i = 0; i < 100; ++i) {
    const Pose2 p = randomPose();
    const Eigen::Vector2d q = randomPoint();
    EXPECT_TRUE(p.transformTo(p.transformFrom(q)).isApprox(q, 1e-12));
  }
}

TEST_F(Pose2Random, ComposeJacobiansMatchFiniteDifferences) {
  for (int i = 0; i < 50; ++i) {
    const Pose2 a = randomPose();
    const Pose2 b = randomPose();
    Eigen::Matrix3d d_a;
    Eigen::Matrix3d d_b;
    a.compose(b, &d_a, &d_b);
    const auto num_a = numericJacobian<3, 3>(
        [&](const Eigen::Vector3d& v) { return (Pose2::fromVector(v) * b).vector(); }, a.vector(), {2});
    const auto num_b = numericJacobian<3, 3>(
        [&](const Eigen::Vector3d& v) { return (a * Pose2::fromVector(v)).vector(); }, b.vector(), {2});
    EXPECT_TRUE(d_a.isApprox(num_a, 1e-6)) << d_a << "\nvs\n" << num_a;
    EXPECT_TRUE(d_b.isApprox(num_b, 1e-6)) << d_b << "\nvs\n" << num_b;
  }
}

TEST_F(Pose2Random, InverseJacobianMatchesFiniteDifferences) {
  for (int i = 0; i < 50; ++i) {
    const Pose2 a = randomPose();
    Eigen::Matrix3d d_a;
    a.inverse(&d_a);
    const auto num = numericJacobian<3, 3>(
        [](const Eigen::Vector3d& v) { return Pose2::fromVector(v).inverse().vector(); },
        a.vector(), {2});
    EXPECT_TRUE(d_a.isApprox(num, 1e-6)) << d_a << "\nvs\n" << num;
  }
}

TEST_F(Pose2Random, BetweenJacobiansMatchFiniteDifferences) {
  for (int i = 0; i < 50; ++i) {
    const Pose2 a = randomPose();
    const Pose2 b = randomPose();
    Eigen::Matrix3d d_a;
    Eigen::Matrix3d d_b;
    a.between(b, &d_a, &d_b);
    const auto num_a = numericJacobian<3, 3>(
        [&](const Eigen::Vector3d& v) { return Pose2::fromVector(v).between(b).vector(); },
        a.vector(), {2});
    const auto num_b = numericJacobian<3, 3>(
        [&](const Eigen::Vector3d& v) { return a.between(Pose2::fromVector(v)).vector(); },
        b.vector(), {2});
    EXPECT_TRUE(d_a.isApprox(num_a, 1e-6)) << d_a << "\nvs\n" << num_a;
    EXPECT_TRUE(d_b.isApprox(num_b, 1e-6)) << d_b << "\nvs\n" << num_b;
  }
}

TEST_F(Pose2Random, PointTransformJacobiansMatchFiniteDifferences) {
  for (int i = 0; i < 50; ++i) {
    const Pose2 a = randomPose();
    const Eigen::Vector2d q = randomPoint();
    Eigen::Matrix<double, 2, 3> from_pose;
    Eigen::Matrix2d from_point;
    Eigen::Matrix<double, 2, 3> to_pose;
    Eigen::Matrix2d to_point;
    a.transformFrom(q, &from_pose, &from_point);
    a.transformTo(q, &to_pose, &to_point);
    const auto num_from_pose = numericJacobian<2, 3>(
        [&](const Eigen::Vector3d& v) { return Pose2::fromVector(v).transformFrom(q); }, a.vector());
    const auto num_from_point = numericJacobian<2, 2>(
        [&](const Eigen::Vector2d& p) { return a.transformFrom(p); }, q);
    const auto num_to_pose = numericJacobian<2, 3>(
        [&](const Eigen::Vector3d& v) { return Pose2::fromVector(v).transformTo(q); }, a.vector());
    const auto num_to_point =
        numericJacobian<2, 2>([&](const Eigen::Vector2d& p) { return a.transformTo(p); }, q);
    EXPECT_TRUE(from_pose.isApprox(num_from_pose, 1e-6)) << from_pose << "\nvs\n" << num_from_pose;
    EXPECT_TRUE(from_point.isApprox(num_from_point, 1e-6));
    EXPECT_TRUE(to_pose.isApprox(num_to_pose, 1e-6)) << to_pose << "\nvs\n" << num_to_pose;
    EXPECT_TRUE(to_point.isApprox(num_to_point, 1e-6));
  }
}

TEST(Pose2, JacobiansAcrossTheHeadingSeam) {
  // Composition whose result sits right at +-pi: the analytic Jacobian stays smooth.
  const Pose2 a(0.3, -0.2, kPi - 1e-3);
  const Pose2 b(1.0, 0.5, 2e-3);
  Eigen::Matrix3d d_a;
  a.compose(b, &d_a);
  EXPECT_DOUBLE_EQ(d_a(2, 2), 1.0);
  EXPECT_NEAR((a * b).theta(), -kPi + 1e-3, 1e-12);
}

}  // namespace
}  // namespace tankside::core
