// One EKF SLAM correction with one observation, at n landmarks: the cost is one rank-4 pass
// over the n x n covariance (O(n^2)).
#include <benchmark/benchmark.h>

#include "tankside/core/slam/ekf_slam.h"
#include "tankside/core/slam/range_bearing_model.h"

namespace {

using namespace tankside::core;

void BM_EkfCorrection(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  EkfSlam ekf(EkfSlamOptions{}, Pose2(), Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal());
  Observation o;
  o.covariance = Eigen::Vector2d(0.01, 0.0004).asDiagonal();
  for (int j = 0; j < n; ++j) {
    o.range_bearing = {2.0 + 0.01 * j, -3.0 + 6.0 * j / n};
    ekf.augment(o, j);
  }
  int slot = 0;
  for (auto _ : state) {
    o.range_bearing = predictRangeBearing(ekf.pose(), ekf.landmarkPosition(slot));
    o.range_bearing.x() += 0.01;
    ekf.update(slot, o);
    slot = (slot + 7) % n;
    benchmark::ClobberMemory();
  }
  state.counters["landmarks"] = ekf.landmarkCount();
}
BENCHMARK(BM_EkfCorrection)->Arg(100)->Arg(500)->Arg(1000)->ArgNames({"landmarks"})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
