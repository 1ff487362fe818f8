#include "tankside/core/scanmatch/local_scan_map.h"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "../features/synthetic_scan.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/scanmatch/scan_matcher.h"

namespace tankside::core {
namespace {

using testing::castScan;
using testing::Wall;

// A corridor 2.4 m wide and 40 m long, with a door recess every 6 m on the left and a
// cross-corridor's opening on the right at x = 9: the walls are long, straight, and seen
// mostly at grazing angles.
std::vector<Wall> longCorridor() {
  std::vector<Wall> walls;
  walls.push_back({{-2.0, -1.2}, {8.0, -1.2}});
  walls.push_back({{10.0, -1.2}, {40.0, -1.2}});
  walls.push_back({{8.0, -1.2}, {8.0, -6.0}});
  walls.push_back({{10.0, -1.2}, {10.0, -6.0}});
  double x = -2.0;
  for (int door = 0; door < 7; ++door) {
    const double d = 3.0 + 6.0 * door;
    walls.push_back({{x, 1.2}, {d, 1.2}});
    walls.push_back({{d, 1.2}, {d, 1.5}});
    walls.push_back({{d, 1.5}, {d + 1.0, 1.5}});
    walls.push_back({{d + 1.0, 1.5}, {d + 1.0, 1.2}});
    x = d + 1.0;
  }
  walls.push_back({{x, 1.2}, {40.0, 1.2}});
  walls.push_back({{-2.0, -1.2}, {-2.0, 1.2}});
  return walls;
}

// A 180-beam fan whose real increment is `scale` times the nominal 1 degree (the scans carry
// the nominal bearings).
RangeScan fanScan(const std::vector<Wall>& walls, const Pose2& pose, double scale, std::mt19937_64& rng) {
  testing::BeamLayout real{-kPi / 2 * scale, degreesToRadians(1.0) * scale, 180, 40.0};
  RangeScan scan = castScan(walls, pose, real, 0.01, 0.0, rng);
  for (int i = 0; i < 180; ++i) scan.readings[static_cast<std::size_t>(i)].bearing_rad = -kPi / 2 + degreesToRadians(1.0) * i;
  return scan;
}

struct Drift {
  double heading_rad = 0.0;
  double position_m = 0.0;
};

// Drives 30 m down the corridor, 5 cm a scan with a gentle weave, chaining the matches.
Drift chainedDrift(const ScanMatcherOptions& options, double fan_scale, unsigned seed) {
  const ScanMatcher matcher(options);
  LocalScanMap map(options.map);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  Pose2 truth(0.0, 0.35, 0.0);
  Pose2 estimate = truth;
  const std::vector<Wall> walls = longCorridor();
  map.add(matcher.prepare(fanScan(walls, truth, fan_scale, rng)), Pose2());
  const int steps = 600;
  for (int k = 1; k <= steps; ++k) {
    const double heading = 0.04 * std::sin(k * 0.02);
    const Pose2 next(0.05 * k, 0.35 + 0.1 * std::sin(k * 0.01), heading);
    const Pose2 motion = truth.inverse() * next;
    truth = next;
    PoseIncrement odometry;
    odometry.delta = Pose2(motion.x() * 1.02, motion.y() + 0.002 * unit(rng), motion.theta() + 0.003 * unit(rng));
    odometry.covariance = Eigen::Vector3d(0.01 * 0.01, 0.01 * 0.01, 0.01 * 0.01).asDiagonal();
    const PreparedScan current = matcher.prepare(fanScan(walls, truth, fan_scale, rng));
    const ScanMatch match = matcher.match(map.reference(), current, odometry);
    const Pose2 step = match.matched() ? match.increment.delta : odometry.delta;
    estimate = estimate * step;
    map.add(current, step, match.matched());
  }
  return {std::abs(wrapAngle(estimate.theta() - truth.theta())), (estimate.translation() - truth.translation()).norm()};
}

TEST(LocalScanMap, KeyScansBoundTheHeadingDriftOfChainedMatches) {
  // A fan 0.5 % narrower than its nominal angles, 600 scans 5 cm apart: matched each to the
  // one before, the small errors of every match chain into degrees; matched to
  // 8 key scans one every 0.3 m or 0.15 rad, far fewer errors chain.
  ScanMatcherOptions chained_options;
  chained_options.map = {1, 0.0, 0.0};
  const Drift chained = chainedDrift(chained_options, 0.995, 3);
  ScanMatcherOptions keyed_options;  // the default
  ASSERT_EQ(keyed_options.map.key_scans, 8);
  const Drift keyed = chainedDrift(keyed_options, 0.995, 3);
  EXPECT_GT(chained.heading_rad, degreesToRadians(2.5));
  EXPECT_LT(keyed.heading_rad, degreesToRadians(1.5));
  EXPECT_LT(keyed.heading_rad * 2.5, chained.heading_rad);
  EXPECT_LT(keyed.position_m, chained.position_m * 0.7);
}

TEST(LocalScanMap, KeepsKeyScansPlacedInTheLatestFrame) {
  ScanMatcherOptions options;
  options.map = {3, 0.5, 0.3};
  const ScanMatcher matcher(options);
  LocalScanMap map(options.map);
  EXPECT_TRUE(map.empty());
  // A wall 3 m ahead, seen from the origin.
  const std::vector<Wall> wall = {{{3.0, -4.0}, {3.0, 4.0}}};
  std::mt19937_64 rng(30);
  const Pose2 start(0.0, 0.0, 0.0);
  map.add(matcher.prepare(castScan(wall, start, testing::denseLayout(), 0.0, 0.0, rng)), Pose2());
  ASSERT_EQ(map.keyScans(), 1);
  ASSERT_FALSE(map.reference().points_m.empty());
  // 0.2 m forward and turned 0.1 rad: below both spacings, so still one key scan, now seen
  // from the new pose (the wall 2.8 m ahead along the old x axis).
  const Pose2 moved(0.2, 0.0, 0.1);
  map.add(matcher.prepare(castScan(wall, moved, testing::denseLayout(), 0.0, 0.0, rng)), moved);
  EXPECT_EQ(map.keyScans(), 1);
  for (std::size_t i = 0; i < map.reference().points_m.size(); ++i) {
    const Eigen::Vector2d world = moved.transformFrom(map.reference().points_m[i]);
    EXPECT_NEAR(world.x(), 3.0, 1e-9);
    EXPECT_NEAR(std::abs(map.reference().normals[i].dot(moved.rotation().transpose() * Eigen::Vector2d::UnitX())), 1.0, 1e-6);
  }
  // A scan whose match was refused joins whatever its spacing ...
  const Pose2 second = moved * Pose2(0.05, 0.0, 0.0);
  map.add(matcher.prepare(castScan(wall, second, testing::denseLayout(), 0.0, 0.0, rng)), Pose2(0.05, 0.0, 0.0), false);
  EXPECT_EQ(map.keyScans(), 2);
  // ... one 0.6 m from the last key scan joins, and a fourth pushes out the first (three kept).
  map.add(matcher.prepare(castScan(wall, second * Pose2(0.6, 0.0, 0.0), testing::denseLayout(), 0.0, 0.0, rng)),
          Pose2(0.6, 0.0, 0.0));
  EXPECT_EQ(map.keyScans(), 3);
  map.add(matcher.prepare(castScan(wall, second * Pose2(1.2, 0.0, 0.0), testing::denseLayout(), 0.0, 0.0, rng)),
          Pose2(0.6, 0.0, 0.0));
  EXPECT_EQ(map.keyScans(), 3);
  const Pose2 last = second * Pose2(1.2, 0.0, 0.0);
  for (const Eigen::Vector2d& p : map.reference().points_m) EXPECT_NEAR(last.transformFrom(p).x(), 3.0, 1e-9);
  map.clear();
  EXPECT_TRUE(map.empty());
  EXPECT_TRUE(map.reference().points_m.empty());

  LocalScanMapOptions bad;
  bad.key_scans = 0;
  EXPECT_THROW(LocalScanMap{bad}, std::invalid_argument);
  bad = {};
  bad.key_travel_m = -1.0;
  EXPECT_THROW(LocalScanMap{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
