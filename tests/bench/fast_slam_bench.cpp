// FastSLAM costs: one filter step at the operating point (1000 particles, 500
// landmarks, 5 sightings, one thread), for a vehicle standing still (the same five landmarks
// seen from the same pose: the particles hardly spread) and for one driving a circle (new
// landmarks come into view, the cloud spreads with the odometry's noise), and resampling with persistent tree maps against a
// resampler that copies every particle's map, measured side by side.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "tankside/core/slam/fast_slam.h"
#include "tankside/core/slam/particle_random.h"
#include "tankside/core/slam/range_bearing_model.h"
#include "tankside/core/slam/resampling.h"

namespace {

using namespace tankside::core;

Eigen::Vector2d gridLandmark(int j) { return {static_cast<double>(j % 25) - 12.0, static_cast<double>(j / 25) - 10.0}; }

Observation seen(const Pose2& pose, int j) {
  Observation o;
  o.range_bearing = predictRangeBearing(pose, gridLandmark(j));
  o.covariance = Eigen::Vector2d(0.01, 0.0004).asDiagonal();
  o.known_id = j;
  return o;
}

void BM_FastSlamStep(benchmark::State& state) {
  FastSlamOptions options;
  options.particles = 1000;
  options.threads = 1;
  options.lifecycle.confirm_sightings = 1;
  options.association.method = state.range(0) == 1 ? AssociationMethod::kKnownIds : AssociationMethod::kJoint;
  options.motion_noise_dof = static_cast<int>(state.range(1));  // 4 is the default, 0 Gaussian
  FastSlam filter(options, Pose2(0.3, 0.4, 0.1), Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal());
  std::vector<Observation> all;
  for (int j = 0; j < 500; ++j) all.push_back(seen(Pose2(0.3, 0.4, 0.1), j));
  filter.correct(all, Stamp::fromSeconds(0.0));
  // The five landmarks nearest the start, seen again at every step.
  const std::vector<int> near = {262, 263, 287, 288, 237};
  const PoseIncrement still{Pose2(0.0, 0.0, 0.0), Eigen::Vector3d(1e-6, 1e-6, 1e-7).asDiagonal()};
  int k = 1;
  for (auto _ : state) {
    std::vector<Observation> set;
    for (const int j : near) set.push_back(seen(Pose2(0.3, 0.4, 0.1), j));
    filter.predict(still);
    const CorrectionReport report = filter.correct(set, Stamp::fromSeconds(0.1 * k++));
    benchmark::DoNotOptimize(report);
  }
  state.counters["landmarks"] = filter.landmarkCount();
  state.counters["resamplings"] = static_cast<double>(filter.resamplings());
}
BENCHMARK(BM_FastSlamStep)
    ->Args({1, 4})
    ->Args({0, 4})
    ->Args({1, 0})
    ->Args({0, 0})
    ->ArgNames({"known_ids", "noise_dof"})
    // The filter's state (resamplings, how much of the maps the particles share) evolves
    // with the steps: a fixed count makes every repetition the same workload.
    ->Iterations(200)
    ->Unit(benchmark::kMillisecond);

// A vehicle driving a circle of 3 m radius through the landmark grid at 0.05 m a step,
// with noisy odometry, seeing the five landmarks nearest its true pose at every step. The
// path and sightings are made before timing; the loop times predict + correct only.
void BM_FastSlamStepMoving(benchmark::State& state) {
  FastSlamOptions options;
  options.particles = 1000;
  options.threads = 1;
  options.lifecycle.confirm_sightings = 1;
  options.association.method = state.range(0) == 1 ? AssociationMethod::kKnownIds : AssociationMethod::kJoint;
  options.motion_noise_dof = static_cast<int>(state.range(1));
  const int steps = 200;
  const double step_m = 0.05;
  const double turn_rad = step_m / 3.0;
  const Pose2 start(0.3, -2.6, 0.0);
  FastSlam filter(options, start, Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal());
  std::vector<Observation> all;
  for (int j = 0; j < 500; ++j) all.push_back(seen(start, j));
  filter.correct(all, Stamp::fromSeconds(0.0));
  ParticleRandom random(7, 0, 0);
  std::vector<PoseIncrement> odometry;
  std::vector<std::vector<Observation>> sightings;
  Pose2 truth = start;
  for (int k = 0; k < steps; ++k) {
    const Pose2 delta(step_m, 0.0, turn_rad);
    truth = truth * delta;
    const Eigen::Vector3d sigma(0.01 * step_m, 0.005 * step_m, 0.02 * turn_rad + 1e-4);
    const Pose2 noisy(delta.x() + sigma.x() * random.normal(), delta.y() + sigma.y() * random.normal(),
                      delta.theta() + sigma.z() * random.normal());
    odometry.push_back({noisy, sigma.cwiseAbs2().asDiagonal()});
    std::vector<std::pair<double, int>> by_distance;
    for (int j = 0; j < 500; ++j) by_distance.emplace_back((gridLandmark(j) - truth.translation()).norm(), j);
    std::partial_sort(by_distance.begin(), by_distance.begin() + 5, by_distance.end());
    std::vector<Observation> set;
    for (int n = 0; n < 5; ++n) set.push_back(seen(truth, by_distance[static_cast<std::size_t>(n)].second));
    sightings.push_back(std::move(set));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    filter.predict(odometry[k]);
    const CorrectionReport report = filter.correct(sightings[k], Stamp::fromSeconds(0.1 * static_cast<double>(k + 1)));
    benchmark::DoNotOptimize(report);
    ++k;
  }
  state.counters["landmarks"] = filter.landmarkCount();
  state.counters["resamplings"] = static_cast<double>(filter.resamplings());
}
BENCHMARK(BM_FastSlamStepMoving)
    ->Args({1, 4})
    ->Args({0, 4})
    ->ArgNames({"known_ids", "noise_dof"})
    ->Iterations(200)  // = steps: one pass over the path per repetition
    ->Unit(benchmark::kMillisecond);

struct TreeParticle {
  PersistentLandmarkMap<ParticleLandmark> map;
};
struct VectorParticle {
  std::vector<ParticleLandmark> map;
};

// Resample 100 particles, then let each change one landmark (the write after resampling is
// where copy-on-write pays); per iteration once with tree maps, once with copied vectors.
void BM_ResampleTreeVsCopy(benchmark::State& state) {
  const int landmarks = static_cast<int>(state.range(0));
  const int particles = 100;
  ParticleLandmark value;
  value.covariance_m2 = Eigen::Matrix2d::Identity();
  std::vector<TreeParticle> trees(particles);
  std::vector<VectorParticle> vectors(particles);
  for (int j = 0; j < landmarks; ++j) trees[0].map.set(j, value);
  vectors[0].map.assign(static_cast<std::size_t>(landmarks), value);
  for (int p = 1; p < particles; ++p) {
    trees[static_cast<std::size_t>(p)] = trees[0];
    vectors[static_cast<std::size_t>(p)] = vectors[0];
  }
  double tree_s = 0.0;
  double copy_s = 0.0;
  std::uint64_t step = 0;
  for (auto _ : state) {
    ParticleRandom random(1, step++, 0);
    std::vector<double> log_weights(particles);
    for (double& w : log_weights) w = 2.0 * random.normal();
    normaliseLogWeights(log_weights);
    const std::vector<int> ancestors = lowVarianceResample(log_weights, random.uniform());
    const int slot = static_cast<int>(random.next() % static_cast<std::uint64_t>(landmarks));

    auto start = std::chrono::steady_clock::now();
    std::vector<TreeParticle> next_trees;
    next_trees.reserve(particles);
    for (const int a : ancestors) next_trees.push_back(trees[static_cast<std::size_t>(a)]);
    for (TreeParticle& p : next_trees) p.map.set(slot, value);
    trees.swap(next_trees);
    next_trees.clear();  // the old generation is released inside the timed region too
    auto middle = std::chrono::steady_clock::now();
    std::vector<VectorParticle> next_vectors;
    next_vectors.reserve(particles);
    for (const int a : ancestors) next_vectors.push_back(vectors[static_cast<std::size_t>(a)]);
    for (VectorParticle& p : next_vectors) p.map[static_cast<std::size_t>(slot)] = value;
    vectors.swap(next_vectors);
    next_vectors.clear();
    auto end = std::chrono::steady_clock::now();

    const double t = std::chrono::duration<double>(middle - start).count();
    tree_s += t;
    copy_s += std::chrono::duration<double>(end - middle).count();
    state.SetIterationTime(t);
  }
  state.counters["copy_us"] = benchmark::Counter(1e6 * copy_s / static_cast<double>(state.iterations()));
  state.counters["tree_us"] = benchmark::Counter(1e6 * tree_s / static_cast<double>(state.iterations()));
  state.counters["copy_over_tree"] = copy_s / tree_s;
}
// Fixed iterations: the timed tree half is fast, and an adaptive count would run the slow copying
// half for minutes.
BENCHMARK(BM_ResampleTreeVsCopy)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->ArgNames({"landmarks"})
    ->UseManualTime()
    ->Iterations(200)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
