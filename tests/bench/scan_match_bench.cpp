// Matching one dense scan to the previous one (core/scanmatch), as the runner does for every
// scan of a dense laser log: 181 beams (1 degree) and 361 beams (0.5 degree) in an office
// corner, odometry 10 cm and 6 degrees off. The features step on the same scan (lines and
// corners, which also runs on every scan) is measured beside it for scale.
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "../core/features/synthetic_scan.h"
#include "tankside/core/features/feature_extractor.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/scanmatch/local_scan_map.h"
#include "tankside/core/scanmatch/odometry_calibration.h"
#include "tankside/core/scanmatch/scan_matcher.h"

namespace {

using namespace tankside::core;

std::vector<testing::Wall> office() {
  return {{{0, 0}, {8, 0}},   {{8, 0}, {8, 3}},   {{8, 3}, {4, 3}},         {{4, 3}, {4, 7}},
          {{4, 7}, {2.2, 7}}, {{1.3, 7}, {0, 7}}, {{0, 7}, {0, 0}},         {{5.5, 0.0}, {5.5, 0.6}},
          {{5.5, 0.6}, {6.3, 0.6}}, {{6.3, 0.6}, {6.3, 0.0}}};
}

testing::BeamLayout layoutOf(int beams) {
  return {-kPi / 2, kPi / (beams - 1), beams, 30.0};
}

const Pose2 kBefore(1.8, 1.4, 0.5);
const Pose2 kMotion(0.45, 0.03, 0.12);

void runMatch(benchmark::State& state, ScanMatcherOptions options, bool calibrated = false) {
  const int beams = static_cast<int>(state.range(0));
  std::mt19937_64 rng(1);
  const ScanMatcher matcher(options);
  const PreparedScan previous = matcher.prepare(testing::castScan(office(), kBefore, layoutOf(beams), 0.01, 0.0, rng));
  const RangeScan current_scan = testing::castScan(office(), kBefore * kMotion, layoutOf(beams), 0.01, 0.0, rng);
  PoseIncrement odometry;
  odometry.delta = Pose2(kMotion.x() + 0.1, kMotion.y() - 0.05, kMotion.theta() + 0.1);
  odometry.covariance = Eigen::Vector3d(0.15 * 0.15, 0.15 * 0.15, 0.12 * 0.12).asDiagonal();
  ScanMatch match;
  OdometryCalibration calibration;
  for (auto _ : state) {
    const PreparedScan current = matcher.prepare(current_scan);  // each scan is prepared once
    if (calibrated) {
      // As the SLAM runner does it: the calibrated prior, then the match into the calibration
      // (its window full after the first 60 iterations, so its refit runs at full size).
      const PoseIncrement prior = calibration.calibrated(odometry);
      match = matcher.match(previous, current, prior, calibration.plausibility(odometry));
      calibration.add(odometry, match);
    } else {
      match = matcher.match(previous, current, odometry);
    }
    benchmark::DoNotOptimize(match);
  }
  state.counters["matched"] = match.matched() ? 1.0 : 0.0;
  state.counters["error_mm"] = 1000.0 * (match.increment.delta.translation() - kMotion.translation()).norm();
  state.counters["error_mdeg"] = 1000.0 * radiansToDegrees(std::abs(wrapAngle(match.increment.delta.theta() - kMotion.theta())));
  state.counters["iterations"] = match.iterations;
}

void BM_ScanMatch(benchmark::State& state) { runMatch(state, ScanMatcherOptions{}); }
BENCHMARK(BM_ScanMatch)->Arg(181)->Arg(361)->Unit(benchmark::kMillisecond);

// The match with the odometry's calibration around it (scanmatch.calibrate_odometry).
void BM_ScanMatchCalibrated(benchmark::State& state) { runMatch(state, ScanMatcherOptions{}, true); }
BENCHMARK(BM_ScanMatchCalibrated)->Arg(181)->Arg(361)->Unit(benchmark::kMillisecond);

// The same scan matched against a local map of 8 key scans 0.3 m apart along the way to the
// previous pose (scanmatch.map_key_scans=8 map_key_travel_m=0.3 map_key_turn_rad=0.15), the
// map rebuilt after the match as the runner does (on a copy, which this also counts).
void BM_ScanMatchAgainstKeyScans(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  std::mt19937_64 rng(1);
  ScanMatcherOptions options;
  options.map = {8, 0.3, 0.15};
  const ScanMatcher matcher(options);
  LocalScanMap map(options.map);
  Pose2 pose = kBefore * Pose2(-2.4, 0.0, 0.0);
  map.add(matcher.prepare(testing::castScan(office(), pose, layoutOf(beams), 0.01, 0.0, rng)), Pose2());
  for (int k = 0; k < 8; ++k) {
    const Pose2 step(0.3, 0.0, 0.0);
    pose = pose * step;
    map.add(matcher.prepare(testing::castScan(office(), pose, layoutOf(beams), 0.01, 0.0, rng)), step);
  }
  const RangeScan current_scan = testing::castScan(office(), kBefore * kMotion, layoutOf(beams), 0.01, 0.0, rng);
  PoseIncrement odometry;
  odometry.delta = Pose2(kMotion.x() + 0.1, kMotion.y() - 0.05, kMotion.theta() + 0.1);
  odometry.covariance = Eigen::Vector3d(0.15 * 0.15, 0.15 * 0.15, 0.12 * 0.12).asDiagonal();
  ScanMatch match;
  for (auto _ : state) {
    const PreparedScan current = matcher.prepare(current_scan);
    match = matcher.match(map.reference(), current, odometry);
    LocalScanMap next = map;  // the runner's map after this scan, without growing this one
    next.add(current, match.increment.delta, match.matched());
    benchmark::DoNotOptimize(next.reference().points_m.size());
  }
  state.counters["matched"] = match.matched() ? 1.0 : 0.0;
  state.counters["key_scans"] = map.keyScans();
  state.counters["error_mm"] = 1000.0 * (match.increment.delta.translation() - kMotion.translation()).norm();
  state.counters["iterations"] = match.iterations;
}
BENCHMARK(BM_ScanMatchAgainstKeyScans)->Arg(181)->Arg(361)->Unit(benchmark::kMillisecond);

void BM_ScanMatchWithoutHeadingSearch(benchmark::State& state) {
  ScanMatcherOptions options;
  options.heading_search_rad = 0.0;
  runMatch(state, options);
}
BENCHMARK(BM_ScanMatchWithoutHeadingSearch)->Arg(181)->Arg(361)->Unit(benchmark::kMillisecond);

void BM_FeaturesOnTheSameScan(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  std::mt19937_64 rng(1);
  const RangeScan scan = testing::castScan(office(), kBefore * kMotion, layoutOf(beams), 0.01, 0.0, rng);
  const FeatureExtractor extractor(FeatureOptions::forProfile(FeatureProfile::kDense));
  for (auto _ : state) {
    const ScanFeatures features = extractor.extract(scan);
    benchmark::DoNotOptimize(features.corners.size());
  }
}
BENCHMARK(BM_FeaturesOnTheSameScan)->Arg(181)->Arg(361)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
