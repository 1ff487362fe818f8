// Lines and corners from one scan: the features step that runs on every forward frame (23
// rangefinder readings) or every dense laser scan (181 beams), in the seed paper's room.
#include <random>

#include <benchmark/benchmark.h>

#include "../core/features/synthetic_scan.h"
#include "tankside/core/features/feature_extractor.h"

namespace {

using namespace tankside::core;

void runFeatures(benchmark::State& state, const testing::BeamLayout& layout,
                 FeatureProfile profile, double range_sigma_m) {
  std::mt19937_64 rng(1);
  // Looking into a corner of the 3 m x 3.5 m tank: two walls and one corner in view.
  const RangeScan scan = testing::castScan(testing::rectangularRoom(3.0, 3.5),
                                           Pose2(1.5, 1.5, 0.9), layout, range_sigma_m, 0.0, rng);
  const FeatureExtractor extractor(FeatureOptions::forProfile(profile));
  std::size_t corners = 0;
  for (auto _ : state) {
    const ScanFeatures features = extractor.extract(scan);
    corners = features.corners.size();
    benchmark::DoNotOptimize(corners);
  }
  state.counters["corners"] = static_cast<double>(corners);
}

void BM_FeaturesRangefinder23(benchmark::State& state) {
  runFeatures(state, testing::rangefinderLayout(), FeatureProfile::kRangefinder, 0.02);
}
BENCHMARK(BM_FeaturesRangefinder23)->Unit(benchmark::kMicrosecond);

void BM_FeaturesDense181(benchmark::State& state) {
  runFeatures(state, testing::denseLayout(), FeatureProfile::kDense, 0.01);
}
BENCHMARK(BM_FeaturesDense181)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
