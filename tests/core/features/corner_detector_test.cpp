#include "tankside/core/features/corner_detector.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "synthetic_scan.h"
#include "tankside/core/features/feature_extractor.h"

namespace tankside::core {
namespace {

using testing::BeamLayout;
using testing::castScan;
using testing::denseLayout;
using testing::rangefinderLayout;
using testing::Wall;

// A square inside corner at `apex`, its walls running back towards the sensor at +-45 degrees.
std::vector<Wall> insideCorner(const Eigen::Vector2d& apex, double arm_m) {
  const double d = arm_m * std::sqrt(0.5);
  return {{apex, apex + Eigen::Vector2d(-d, d)}, {apex, apex + Eigen::Vector2d(-d, -d)}};
}

ScanFeatures featuresOf(const RangeScan& scan, FeatureProfile profile) {
  return FeatureExtractor(FeatureOptions::forProfile(profile)).extract(scan);
}

TEST(CornerDetector, InsideCornerAtKnownPosition) {
  const Eigen::Vector2d apex(1.8, 0.2);
  std::mt19937_64 rng(11);
  const RangeScan scan = castScan(insideCorner(apex, 1.5), Pose2(), rangefinderLayout(), 0.01,
                                  0.0, rng);
  const ScanFeatures f = featuresOf(scan, FeatureProfile::kRangefinder);
  ASSERT_EQ(f.lines.lines.size(), 2u);
  ASSERT_EQ(f.corners.size(), 1u);
  const DetectedCorner& c = f.corners[0];
  EXPECT_LT((c.feature.position_m - apex).norm(), 0.03);
  EXPECT_NEAR(c.feature.range_m, apex.norm(), 0.03);
  EXPECT_NEAR(c.feature.bearing_rad, std::atan2(apex.y(), apex.x()), 0.02);
  EXPECT_NEAR(c.feature.angle_rad, kPi / 2, 0.05);
  EXPECT_EQ(c.shape, CornerShape::kConcave);
  EXPECT_EQ(c.feature.associated_landmark, -1);
  EXPECT_GT(c.feature.covariance_range_bearing.determinant(), 0.0);
  EXPECT_EQ(f.cornerFeatures().size(), 1u);
  EXPECT_EQ(f.lineFeatures().size(), 2u);
}

TEST(CornerDetector, CornerPointingAtTheSensorIsConvex) {
  const Eigen::Vector2d apex(1.5, 0.0);
  const std::vector<Wall> box = {{apex, {2.5, 1.0}}, {apex, {2.5, -1.0}}};
  std::mt19937_64 rng(12);
  const RangeScan scan = castScan(box, Pose2(), denseLayout(), 0.01, 0.0, rng);
  const ScanFeatures f = featuresOf(scan, FeatureProfile::kDense);
  ASSERT_EQ(f.corners.size(), 1u);
  EXPECT_EQ(f.corners[0].shape, CornerShape::kConvex);
  EXPECT_LT((f.corners[0].feature.position_m - apex).norm(), 0.02);
}

TEST(CornerDetector, FarVirtualIntersectionIsNoCorner) {
  // A wall ahead ending at y = -0.3 and a wall to the left ending at x = 1.2: their lines
  // meet at (2, 1), 1.3 m and 0.8 m from the nearest end of each.
  const std::vector<Wall> walls = {{{2.0, -1.5}, {2.0, -0.3}}, {{0.3, 1.0}, {1.2, 1.0}}};
  std::mt19937_64 rng(13);
  const RangeScan scan = castScan(walls, Pose2(), denseLayout(), 0.01, 0.0, rng);
  const ScanFeatures f = featuresOf(scan, FeatureProfile::kDense);
  ASSERT_EQ(f.lines.lines.size(), 2u);
  EXPECT_TRUE(f.corners.empty());
}

TEST(CornerDetector, ShallowBendIsNoCorner) {
  // Two walls meeting at 25 degrees: both are lines, the bend is below the corner angle.
  const Eigen::Vector2d apex(2.0, 0.0);
  const double turn = degreesToRadians(25.0);
  const std::vector<Wall> walls = {{{2.0, -2.0}, apex},
                                   {apex, apex + 2.0 * Eigen::Vector2d(-std::sin(turn), std::cos(turn))}};
  std::mt19937_64 rng(14);
  const RangeScan scan = castScan(walls, Pose2(), denseLayout(), 0.005, 0.0, rng);
  const ScanFeatures f = featuresOf(scan, FeatureProfile::kDense);
  ASSERT_EQ(f.lines.lines.size(), 2u);
  EXPECT_TRUE(f.corners.empty());
}

// Room corners found from `pose` in world coordinates must each be one of the room's four.
int checkRoomCorners(const Pose2& pose, const BeamLayout& layout, FeatureProfile profile,
                     double range_sigma, std::uint64_t seed, double tolerance_m) {
  const double width = 3.0;
  const double height = 3.5;
  const std::vector<Eigen::Vector2d> truth = {{0.0, 0.0}, {width, 0.0}, {width, height}, {0.0, height}};
  std::mt19937_64 rng(seed);
  const RangeScan scan =
      castScan(testing::rectangularRoom(width, height), pose, layout, range_sigma, 0.0, rng);
  const ScanFeatures f = featuresOf(scan, profile);
  for (const DetectedCorner& c : f.corners) {
    const Eigen::Vector2d world = pose.transformFrom(c.feature.position_m);
    double nearest = 1e9;
    for (const auto& t : truth) nearest = std::min(nearest, (world - t).norm());
    EXPECT_LT(nearest, tolerance_m) << "corner at " << world.transpose();
    EXPECT_EQ(c.shape, CornerShape::kConcave);
  }
  return static_cast<int>(f.corners.size());
}

TEST(CornerDetector, RectangularRoomCornersFromKnownPoses) {
  // The seed paper's 3 m x 3.5 m tank. The rangefinder looks at one corner at a time.
  EXPECT_EQ(checkRoomCorners(Pose2(1.5, 1.5, std::atan2(2.0, 1.5)), rangefinderLayout(),
                             FeatureProfile::kRangefinder, 0.02, 21, 0.05), 1);
  EXPECT_EQ(checkRoomCorners(Pose2(1.0, 2.5, std::atan2(-2.5, -1.0)), rangefinderLayout(),
                             FeatureProfile::kRangefinder, 0.02, 22, 0.05), 1);
  EXPECT_EQ(checkRoomCorners(Pose2(2.0, 1.0, 0.0), rangefinderLayout(),
                             FeatureProfile::kRangefinder, 0.02, 23, 0.05), 0);  // a bare wall
  // A dense scanner in the middle sees the two corners ahead of it.
  EXPECT_EQ(checkRoomCorners(Pose2(1.5, 1.75, 0.3), denseLayout(), FeatureProfile::kDense, 0.01,
                             24, 0.03), 2);
  EXPECT_EQ(checkRoomCorners(Pose2(0.8, 0.9, 2.0), denseLayout(), FeatureProfile::kDense, 0.01,
                             25, 0.03), 2);
}

struct Consistency {
  int found = 0;
  double mean_nees = 0.0;
  double mean_error_m = 0.0;
};

// Monte Carlo over noisy scans of one inside corner: the corner's covariance must describe
// its actual error, so the normalised squared error averages 2 (chi-square, 2 dof).
Consistency cornerConsistency(const BeamLayout& layout, FeatureProfile profile,
                              const Eigen::Vector2d& apex, double range_sigma,
                              double bearing_sigma, int trials) {
  FeatureOptions options = FeatureOptions::forProfile(profile);
  options.lines.bearing_sigma_rad = bearing_sigma;
  const FeatureExtractor extractor(options);
  std::mt19937_64 rng(31);
  Consistency out;
  for (int k = 0; k < trials; ++k) {
    const RangeScan scan =
        castScan(insideCorner(apex, 1.5), Pose2(), layout, range_sigma, bearing_sigma, rng);
    const ScanFeatures f = extractor.extract(scan);
    if (f.corners.size() != 1) continue;
    const CornerFeature& c = f.corners[0].feature;
    const Eigen::Vector2d error(c.range_m - apex.norm(),
                                wrapAngle(c.bearing_rad - std::atan2(apex.y(), apex.x())));
    out.mean_nees += error.dot(c.covariance_range_bearing.inverse() * error);
    out.mean_error_m += (c.position_m - apex).norm();
    ++out.found;
  }
  out.mean_nees /= std::max(out.found, 1);
  out.mean_error_m /= std::max(out.found, 1);
  return out;
}

TEST(CornerDetector, CovarianceIsConsistentForTheRangefinder) {
  const Consistency c = cornerConsistency(rangefinderLayout(), FeatureProfile::kRangefinder,
                                          {1.8, 0.1}, 0.03, 0.002, 200);
  std::printf("rangefinder corner: found %d/200, mean error %.4f m, mean NEES %.3f\n", c.found,
              c.mean_error_m, c.mean_nees);
  EXPECT_GE(c.found, 190);
  EXPECT_LT(c.mean_error_m, 0.05);
  EXPECT_GT(c.mean_nees, 1.5);
  EXPECT_LT(c.mean_nees, 2.6);
}

TEST(CornerDetector, CovarianceIsConsistentForDenseScans) {
  const Consistency c = cornerConsistency(denseLayout(), FeatureProfile::kDense, {3.0, 0.5},
                                          0.015, 0.001, 200);
  std::printf("dense corner: found %d/200, mean error %.4f m, mean NEES %.3f\n", c.found,
              c.mean_error_m, c.mean_nees);
  EXPECT_GE(c.found, 190);
  EXPECT_LT(c.mean_error_m, 0.02);
  EXPECT_GT(c.mean_nees, 1.5);
  EXPECT_LT(c.mean_nees, 2.6);
}

TEST(CornerDetector, IntersectionJacobiansMatchFiniteDifferences) {
  LineFit a;
  a.alpha_rad = 0.3;
  a.r_m = 2.0;
  LineFit b;
  b.alpha_rad = 1.9;
  b.r_m = 1.2;
  Eigen::Matrix2d d_a;
  Eigen::Matrix2d d_b;
  const auto p = intersectLines(a, b, &d_a, &d_b);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(a.signedDistance(*p), 0.0, 1e-12);
  EXPECT_NEAR(b.signedDistance(*p), 0.0, 1e-12);
  const double h = 1e-6;
  for (int which = 0; which < 2; ++which) {
    for (int param = 0; param < 2; ++param) {
      LineFit plus_a = a, minus_a = a, plus_b = b, minus_b = b;
      LineFit& plus = which == 0 ? plus_a : plus_b;
      LineFit& minus = which == 0 ? minus_a : minus_b;
      (param == 0 ? plus.alpha_rad : plus.r_m) += h;
      (param == 0 ? minus.alpha_rad : minus.r_m) -= h;
      const Eigen::Vector2d numeric =
          (*intersectLines(plus_a, plus_b) - *intersectLines(minus_a, minus_b)) / (2 * h);
      const Eigen::Matrix2d& analytic = which == 0 ? d_a : d_b;
      EXPECT_LT((analytic.col(param) - numeric).norm(), 1e-6) << which << " " << param;
    }
  }
  LineFit parallel = a;
  parallel.r_m = 3.0;
  EXPECT_FALSE(intersectLines(a, parallel).has_value());
}

TEST(CornerDetector, RangeBearingJacobianMatchesFiniteDifferences) {
  const Eigen::Vector2d p(-1.2, 0.7);
  Eigen::Matrix2d d;
  const Eigen::Vector2d rb = rangeBearingOf(p, &d);
  EXPECT_NEAR(rb.x(), p.norm(), 1e-12);
  EXPECT_NEAR(rb.y(), std::atan2(0.7, -1.2), 1e-12);
  const double h = 1e-6;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d e = Eigen::Vector2d::Unit(k) * h;
    const Eigen::Vector2d numeric = (rangeBearingOf(p + e) - rangeBearingOf(p - e)) / (2 * h);
    EXPECT_LT((d.col(k) - numeric).norm(), 1e-6);
  }
}

TEST(CornerDetector, RefusesBadOptions) {
  CornerDetectorOptions o;
  o.min_corner_angle_rad = 2.0;
  try {
    CornerDetector detector(o);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_corner_angle_rad"), std::string::npos);
  }
  o = {};
  o.corner_max_endpoint_distance_m = 0.0;
  try {
    CornerDetector detector(o);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("corner_max_endpoint_distance_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace tankside::core
