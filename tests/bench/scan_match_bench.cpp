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
