#include "tankside/core/eval/trajectory_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tankside/core/model/angle.h"

namespace tankside::core {
namespace {

std::vector<TruthSample> circleTruth() {
  std::vector<TruthSample> truth;
  for (int i = 0; i <= 100; ++i) {
    const double a = i * 0.0628;
    truth.push_back({i * 0.1, Pose2(2.0 * std::cos(a), 2.0 * std::sin(a), a + kPi / 2)});
  }
  return truth;
}

TEST(TrajectoryMetrics, RigidlyMovedTrajectoryHasZeroAte) {
  const auto truth = circleTruth();
  const Pose2 offset(1.5, -0.7, 0.4);
  std::vector<TrajectoryRow> rows;
  for (const auto& s : truth) rows.push_back({s.t_s, offset * s.world_from_body, Eigen::Matrix3d::Identity()});
  const TrajectoryMetrics m = evaluateTrajectory(rows, truth);
  ASSERT_TRUE(m.ate_rmse_m.has_value());
  EXPECT_NEAR(*m.ate_rmse_m, 0.0, 1e-9);
  EXPECT_GT(*m.rmse_unaligned_m, 1.0);
  EXPECT_EQ(m.compared_rows, truth.size());
}

TEST(TrajectoryMetrics, ErrorsAsEstimated) {
  const auto truth = circleTruth();
  std::vector<TrajectoryRow> rows;
  for (const auto& s : truth) {
    const Pose2& p = s.world_from_body;
    rows.push_back({s.t_s, Pose2(p.x() + 0.3, p.y() - 0.4, p.theta()), Eigen::Matrix3d::Identity() * 0.25});
  }
  const TrajectoryMetrics m = evaluateTrajectory(rows, truth);
  EXPECT_NEAR(*m.rmse_unaligned_m, 0.5, 1e-9);
  EXPECT_NEAR(*m.max_error_m, 0.5, 1e-9);
  EXPECT_NEAR(*m.final_error_m, 0.5, 1e-9);
  EXPECT_NEAR(*m.ate_rmse_m, 0.0, 1e-9) << "a pure translation aligns away";
  EXPECT_NEAR(*m.nees_mean, 0.25 / 0.25, 1e-9);  // e^T P^-1 e = 0.25 / 0.25
}

TEST(TrajectoryMetrics, InterpolatesTruthBetweenSamples) {
  const std::vector<TruthSample> truth = {{0.0, Pose2(0, 0, 3.0)}, {1.0, Pose2(1, 2, -3.0)}};
  const auto mid = interpolateTruth(truth, 0.25);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->x(), 0.25, 1e-12);
  EXPECT_NEAR(mid->y(), 0.5, 1e-12);
  // Heading interpolated the short way across +-pi.
  EXPECT_NEAR(mid->theta(), wrapAngle(3.0 + 0.25 * (2 * kPi - 6.0)), 1e-12);
  EXPECT_FALSE(interpolateTruth(truth, 1.5).has_value());
  EXPECT_FALSE(interpolateTruth(truth, -0.1).has_value());
}

TEST(TrajectoryMetrics, NoTruthMeansNoMetrics) {
  const std::vector<TrajectoryRow> rows = {{0.0, Pose2(), Eigen::Matrix3d::Identity()}};
  const TrajectoryMetrics m = evaluateTrajectory(rows, {});
  EXPECT_FALSE(m.ate_rmse_m.has_value());
  EXPECT_FALSE(m.rmse_unaligned_m.has_value());
  EXPECT_FALSE(m.nees_mean.has_value());
  EXPECT_EQ(m.compared_rows, 0u);
}

TEST(TrajectoryMetrics, SingularCovarianceRowsAreLeftOutOfNees) {
  const auto truth = circleTruth();
  std::vector<TrajectoryRow> rows;
  for (const auto& s : truth) rows.push_back({s.t_s, s.world_from_body, Eigen::Matrix3d::Zero()});
  const TrajectoryMetrics m = evaluateTrajectory(rows, truth);
  EXPECT_FALSE(m.nees_mean.has_value());
  EXPECT_EQ(m.nees_rows, 0u);
}

}  // namespace
}  // namespace tankside::core
