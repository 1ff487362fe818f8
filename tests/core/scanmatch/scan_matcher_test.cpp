#include "tankside/core/scanmatch/scan_matcher.h"

#include <cmath>
#include <random>
#include <string>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "../features/synthetic_scan.h"
#include "tankside/core/model/angle.h"

namespace tankside::core {
namespace {

using testing::castScan;
using testing::denseLayout;
using testing::Wall;

// An L-shaped office: walls in every direction, a doorway, a cabinet.
std::vector<Wall> office() {
  return {{{0, 0}, {8, 0}},     {{8, 0}, {8, 3}},     {{8, 3}, {4, 3}},     {{4, 3}, {4, 7}},
          {{4, 7}, {2.2, 7}},   {{1.3, 7}, {0, 7}},   {{0, 7}, {0, 0}},     {{5.5, 0.0}, {5.5, 0.6}},
          {{5.5, 0.6}, {6.3, 0.6}}, {{6.3, 0.6}, {6.3, 0.0}}};
}

// A straight corridor 2 m wide and 40 m long: along it, the walls say nothing.
std::vector<Wall> corridor() { return {{{-20, -1}, {20, -1}}, {{-20, 1}, {20, 1}}}; }

PoseIncrement odometryPrior(const Pose2& delta, double sigma_m, double sigma_rad) {
  PoseIncrement prior;
  prior.delta = delta;
  prior.covariance = Eigen::Vector3d(sigma_m * sigma_m, sigma_m * sigma_m, sigma_rad * sigma_rad).asDiagonal();
  return prior;
}

Eigen::Vector3d errorOf(const ScanMatch& match, const Pose2& truth) {
  Eigen::Vector3d e = match.increment.delta.vector() - truth.vector();
  e.z() = wrapAngle(e.z());
  return e;
}

TEST(ScanMatcher, RecoversTheMotionFromOdometryThatIsOff) {
  const ScanMatcher matcher{ScanMatcherOptions{}};
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  int matched = 0;
  double worst_position_m = 0.0;
  double worst_heading_rad = 0.0;
  double nees = 0.0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose2 before(1.5 + 0.05 * trial, 1.2 + 0.02 * trial, 0.15 * trial);
    const Pose2 truth(0.4 + 0.2 * n(rng), 0.05 * n(rng), 0.3 * n(rng));
    const Pose2 after = before * truth;
    const PreparedScan previous = matcher.prepare(castScan(office(), before, denseLayout(), 0.01, 0.0, rng));
    const PreparedScan current = matcher.prepare(castScan(office(), after, denseLayout(), 0.01, 0.0, rng));
    // Odometry 10 cm and 6 degrees off, and saying so.
    const Pose2 reported(truth.x() + 0.1, truth.y() - 0.05, truth.theta() + 0.1);
    const ScanMatch match = matcher.match(previous, current, odometryPrior(reported, 0.15, 0.12));
    if (!match.matched()) continue;
    ++matched;
    const Eigen::Vector3d e = errorOf(match, truth);
    worst_position_m = std::max(worst_position_m, e.head<2>().norm());
    worst_heading_rad = std::max(worst_heading_rad, std::abs(e.z()));
    nees += e.dot(match.increment.covariance.inverse() * e);
    EXPECT_GT(match.paired_points, 60);
    EXPECT_LT(match.rms_residual_m, 0.03);
  }
  EXPECT_GE(matched, trials - 1);
  EXPECT_LT(worst_position_m, 0.03);
  EXPECT_LT(worst_heading_rad, degreesToRadians(0.5));
  // The covariance does not claim more than the match delivers (3 degrees of freedom).
  EXPECT_LT(nees / matched, 6.0);
}

TEST(ScanMatcher, ACorridorLeavesTheDirectionAlongItToTheOdometry) {
  const ScanMatcher matcher{ScanMatcherOptions{}};
  std::mt19937_64 rng(12);
  const Pose2 before(0.0, 0.2, 0.0);
  const Pose2 truth(0.5, -0.1, 0.05);
  const PreparedScan previous = matcher.prepare(castScan(corridor(), before, denseLayout(), 0.01, 0.0, rng));
  const PreparedScan current = matcher.prepare(castScan(corridor(), before * truth, denseLayout(), 0.01, 0.0, rng));
  // 15 cm short along the corridor, 8 cm off across it, 3 degrees off in heading.
  const Pose2 reported(0.35, -0.02, 0.1);
  const ScanMatch match = matcher.match(previous, current, odometryPrior(reported, 0.2, 0.1));
  ASSERT_TRUE(match.matched()) << scanMatchStatusName(match.status);
  const Eigen::Vector3d e = errorOf(match, truth);
  // Across the corridor and in heading the walls decide ...
  EXPECT_NEAR(e.y(), 0.0, 0.02);
  EXPECT_NEAR(e.z(), 0.0, degreesToRadians(0.5));
  // ... along it the odometry does, and the covariance says so.
  EXPECT_NEAR(match.increment.delta.x(), reported.x(), 0.03);
  EXPECT_GT(std::sqrt(match.increment.covariance(0, 0)), 0.1);
  EXPECT_LT(std::sqrt(match.increment.covariance(1, 1)), 0.03);
}

TEST(ScanMatcher, RefusesScansThatShareNothing) {
  const ScanMatcher matcher{ScanMatcherOptions{}};
  std::mt19937_64 rng(13);
  // Two different rooms: no wall of one is where the other's are.
  const std::vector<Wall> small = {{{0, 0}, {3, 0}}, {{3, 0}, {3, 3}}, {{3, 3}, {0, 3}}, {{0, 3}, {0, 0}}};
  const std::vector<Wall> large = {{{-5, -5}, {9, -5}}, {{9, -5}, {9, 9}}, {{9, 9}, {-5, 9}}, {{-5, 9}, {-5, -5}}};
  const PreparedScan previous = matcher.prepare(castScan(small, Pose2(1.5, 1.5, 0.0), denseLayout(), 0.01, 0.0, rng));
  const PreparedScan current = matcher.prepare(castScan(large, Pose2(1.5, 1.5, 0.0), denseLayout(), 0.01, 0.0, rng));
  const PoseIncrement prior = odometryPrior(Pose2(0.1, 0.0, 0.0), 0.1, 0.05);
  const ScanMatch match = matcher.match(previous, current, prior);
  EXPECT_FALSE(match.matched());
  EXPECT_EQ(match.status, ScanMatchStatus::kTooFewPairs);
  // A refused match hands back the odometry unchanged.
  EXPECT_TRUE(match.increment.delta.isApprox(prior.delta));
  EXPECT_TRUE(match.increment.covariance.isApprox(prior.covariance));
}

TEST(ScanMatcher, RefusesAMatchFarOutsideTheOdometry) {
  std::mt19937_64 rng(14);
  const Pose2 before(2.0, 1.5, 0.3);
  const Pose2 truth(0.3, 0.0, 0.0);
  ScanMatcherOptions options;
  const ScanMatcher matcher{options};
  const PreparedScan previous = matcher.prepare(castScan(office(), before, denseLayout(), 0.01, 0.0, rng));
  const PreparedScan current = matcher.prepare(castScan(office(), before * truth, denseLayout(), 0.01, 0.0, rng));
  // Odometry 12 cm long, claiming 5 cm: the walls move the match about 2.4 sigma from it,
  // which the default gate accepts and a gate of 1 sigma squared refuses.
  const PoseIncrement prior = odometryPrior(Pose2(0.42, 0.0, 0.0), 0.05, 0.05);
  const ScanMatch accepted = matcher.match(previous, current, prior);
  ASSERT_TRUE(accepted.matched()) << scanMatchStatusName(accepted.status);
  EXPECT_NEAR(accepted.increment.delta.x(), truth.x(), 0.02);
  options.max_odometry_mahalanobis2 = 1.0;
  const ScanMatch refused = ScanMatcher{options}.match(previous, current, prior);
  EXPECT_EQ(refused.status, ScanMatchStatus::kFarFromOdometry);
  EXPECT_NEAR(refused.odometry_mahalanobis2, accepted.odometry_mahalanobis2, 1e-9);
  EXPECT_GT(refused.odometry_mahalanobis2, 1.0);
  EXPECT_TRUE(refused.increment.delta.isApprox(prior.delta));
}

TEST(ScanMatcher, PlausibilityIsJudgedAgainstTheModelNotATighterPrior) {
  std::mt19937_64 rng(19);
  const Pose2 before(2.0, 1.5, 0.3);
  const Pose2 truth(0.3, 0.0, 0.02);
  const ScanMatcher matcher{ScanMatcherOptions{}};
  const PreparedScan previous = matcher.prepare(castScan(office(), before, denseLayout(), 0.01, 0.0, rng));
  const PreparedScan current = matcher.prepare(castScan(office(), before * truth, denseLayout(), 0.01, 0.0, rng));
  // The odometry 12 cm long and 2 degrees off: well inside its model (15 cm, 7 degrees), far
  // outside a prior calibrated to 2 cm and 0.3 degrees (a wheel that slipped once).
  const Pose2 reported(0.42, 0.0, 0.02 + degreesToRadians(2.0));
  const PoseIncrement model = odometryPrior(reported, 0.15, 0.12);
  const PoseIncrement calibrated = odometryPrior(reported, 0.02, degreesToRadians(0.3));
  // Given the tight prior alone (the former behaviour), the match is pulled most of the way
  // to the slipped odometry: 6 cm and a degree off, and far outside that prior.
  const ScanMatch alone = matcher.match(previous, current, calibrated);
  ASSERT_TRUE(alone.matched()) << scanMatchStatusName(alone.status);
  EXPECT_GT(alone.prior_mahalanobis2, ScanMatcherOptions{}.prior_conflict_mahalanobis2);
  EXPECT_GT(errorOf(alone, truth).head<2>().norm(), 0.04);
  EXPECT_GT(std::abs(errorOf(alone, truth).z()), degreesToRadians(0.8));
  // ... judged against the model it is made again from the model and kept, and it is right.
  const ScanMatch judged = matcher.match(previous, current, calibrated, model.covariance);
  ASSERT_TRUE(judged.matched()) << scanMatchStatusName(judged.status);
  EXPECT_TRUE(judged.from_model_prior);
  EXPECT_TRUE(judged.prior_covariance.isApprox(model.covariance));
  EXPECT_LT(judged.odometry_mahalanobis2, 21.1);
  const Eigen::Vector3d e = errorOf(judged, truth);
  EXPECT_LT(e.head<2>().norm(), 0.02);
  EXPECT_LT(std::abs(e.z()), degreesToRadians(0.3));
  // A prior that agrees with the scans is used as it is, without a second match.
  const PoseIncrement agreeing = odometryPrior(Pose2(0.305, 0.0, 0.02), 0.02, degreesToRadians(0.3));
  const ScanMatch kept = matcher.match(previous, current, agreeing, model.covariance);
  ASSERT_TRUE(kept.matched());
  EXPECT_FALSE(kept.from_model_prior);
  EXPECT_TRUE(kept.prior_covariance.isApprox(agreeing.covariance));
  // A bad plausibility covariance is refused by name.
  EXPECT_THROW(matcher.match(previous, current, calibrated, Eigen::Matrix3d::Zero()), std::invalid_argument);
}

TEST(ScanMatcher, ARoundRoomLeavesTheHeadingToTheOdometry) {
  // Walls on a circle around the robot: the scans say where it is, not which way it faces.
  std::vector<Wall> round;
  const int facets = 3600;
  for (int k = 0; k < facets; ++k) {
    const double a = 2.0 * kPi * k / facets;
    const double b = 2.0 * kPi * (k + 1) / facets;
    round.push_back({{3.0 * std::cos(a), 3.0 * std::sin(a)}, {3.0 * std::cos(b), 3.0 * std::sin(b)}});
  }
  const ScanMatcher matcher{ScanMatcherOptions{}};
  std::mt19937_64 rng(20);
  const Pose2 before(0.0, 0.0, 0.0);
  const Pose2 truth(0.1, 0.05, 0.04);
  const PreparedScan previous = matcher.prepare(castScan(round, before, denseLayout(), 0.005, 0.0, rng));
  const PreparedScan current = matcher.prepare(castScan(round, before * truth, denseLayout(), 0.005, 0.0, rng));
  // Heading 0.7 degrees off, and saying 1 degree.
  const Pose2 reported(0.12, 0.04, 0.04 + degreesToRadians(0.7));
  const PoseIncrement prior = odometryPrior(reported, 0.05, degreesToRadians(1.0));
  const ScanMatch match = matcher.match(previous, current, prior);
  ASSERT_TRUE(match.matched()) << scanMatchStatusName(match.status);
  EXPECT_GE(match.degenerate_directions, 1);
  // The heading is the odometry's, with the odometry's variance ...
  EXPECT_NEAR(match.increment.delta.theta(), reported.theta(), degreesToRadians(0.02));
  EXPECT_NEAR(std::sqrt(match.increment.covariance(2, 2)), degreesToRadians(1.0), degreesToRadians(0.05));
  // ... and the position the walls'.
  EXPECT_NEAR(match.increment.delta.x(), truth.x(), 0.01);
  EXPECT_NEAR(match.increment.delta.y(), truth.y(), 0.01);
  EXPECT_LT(std::sqrt(match.increment.covariance(0, 0)), 0.02);
}

TEST(ScanMatcher, EmptyAndTinyScansAreOutcomesNotErrors) {
  const ScanMatcher matcher{ScanMatcherOptions{}};
  RangeScan empty;
  empty.max_range_m = 30.0;
  const PreparedScan nothing = matcher.prepare(empty);
  EXPECT_TRUE(nothing.points_m.empty());
  std::mt19937_64 rng(15);
  const PreparedScan room = matcher.prepare(castScan(office(), Pose2(2, 1, 0), denseLayout(), 0.01, 0.0, rng));
  const PoseIncrement prior = odometryPrior(Pose2(0.1, 0.0, 0.0), 0.1, 0.1);
  EXPECT_EQ(matcher.match(nothing, room, prior).status, ScanMatchStatus::kTooFewPoints);
  EXPECT_EQ(matcher.match(room, nothing, prior).status, ScanMatchStatus::kTooFewPoints);
}

TEST(ScanMatcher, PreparedNormalsAreThoseOfTheWalls) {
  const ScanMatcher matcher{ScanMatcherOptions{}};
  std::mt19937_64 rng(16);
  // Facing the wall x = 8 from (2, 1.5): points on it have normals along x.
  const PreparedScan scan = matcher.prepare(castScan(office(), Pose2(2.0, 1.5, 0.0), denseLayout(), 0.01, 0.0, rng));
  int on_far_wall = 0;
  for (std::size_t i = 0; i < scan.points_m.size(); ++i) {
    if (std::abs(scan.points_m[i].x() - 6.0) > 0.05 || scan.normals[i].isZero()) continue;
    ++on_far_wall;
    EXPECT_NEAR(std::abs(scan.normals[i].x()), 1.0, 0.01);
  }
  EXPECT_GT(on_far_wall, 20);
  EXPECT_GT(scan.withNormals(), scan.points_m.size() * 8 / 10);
}

TEST(ScanMatcher, TheGridFindsTheNearestPointAsAFullSearchDoes) {
  const ScanMatcher matcher{ScanMatcherOptions{}};
  std::mt19937_64 rng(18);
  const PreparedScan scan = matcher.prepare(castScan(office(), Pose2(2.0, 1.5, 0.7), denseLayout(), 0.01, 0.0, rng));
  std::uniform_real_distribution<double> coordinate(-3.0, 9.0);
  for (int query = 0; query < 2000; ++query) {
    const Eigen::Vector2d p(coordinate(rng), coordinate(rng));
    const double radius = query % 2 == 0 ? 0.25 : 1.3;
    int expected = -1;
    double expected_d2 = radius * radius;
    for (std::size_t j = 0; j < scan.points_m.size(); ++j) {
      const double d2 = (scan.points_m[j] - p).squaredNorm();
      if (!scan.normals[j].isZero() && d2 < expected_d2) {
        expected_d2 = d2;
        expected = static_cast<int>(j);
      }
    }
    double d2 = 0.0;
    ASSERT_EQ(scan.nearestWithNormal(p, radius, &d2), expected) << p.transpose() << " within " << radius;
    if (expected >= 0) {
      EXPECT_DOUBLE_EQ(d2, expected_d2);
    }
  }
}

TEST(ScanMatcher, RefusesABadPriorAndBadOptions) {
  const ScanMatcher matcher{ScanMatcherOptions{}};
  std::mt19937_64 rng(17);
  const PreparedScan room = matcher.prepare(castScan(office(), Pose2(2, 1, 0), denseLayout(), 0.01, 0.0, rng));
  PoseIncrement singular;
  EXPECT_THROW(matcher.match(room, room, singular), std::invalid_argument);

  const auto refused = [](ScanMatcherOptions o, const std::string& field) {
    try {
      o.check();
      ADD_FAILURE() << field << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ScanMatcherOptions o;
  o.final_pair_distance_m = 2.0;  // above the initial one
  refused(o, "final_pair_distance_m");
  o = {};
  o.point_sigma_m = 0.0;
  refused(o, "point_sigma_m");
  o = {};
  o.max_independent_points = 0.5;
  refused(o, "max_independent_points");
  o = {};
  o.min_paired_fraction = 1.5;
  refused(o, "min_paired_fraction");
}

}  // namespace
}  // namespace tankside::core
