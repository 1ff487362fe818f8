// Pose composition with and without its Jacobians: the inner operation of every EKF
// prediction and FastSLAM particle step.
#include <benchmark/benchmark.h>

#include "tankside/core/model/pose2.h"

namespace {

using tankside::core::Pose2;

void BM_Pose2Compose(benchmark::State& state) {
  Pose2 pose(0.1, 0.2, 0.3);
  const Pose2 step(0.01, 0.002, 0.001);
  for (auto _ : state) {
    pose = pose * step;
    benchmark::DoNotOptimize(pose);
  }
}
BENCHMARK(BM_Pose2Compose);

void BM_Pose2ComposeWithJacobians(benchmark::State& state) {
  Pose2 pose(0.1, 0.2, 0.3);
  const Pose2 step(0.01, 0.002, 0.001);
  Eigen::Matrix3d d_pose;
  Eigen::Matrix3d d_step;
  for (auto _ : state) {
    pose = pose.compose(step, &d_pose, &d_step);
    benchmark::DoNotOptimize(pose);
    benchmark::DoNotOptimize(d_pose);
  }
}
BENCHMARK(BM_Pose2ComposeWithJacobians);

}  // namespace

BENCHMARK_MAIN();
