// Rendering cost of the simulator's two cameras at 640x480. The target: both cameras at 30 Hz
// each, five times faster than real time on one core, i.e. a forward + downward frame pair
// in at most 6.7 ms.
#include <cmath>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

#include "tankside/core/sim/downward_camera_renderer.h"
#include "tankside/core/sim/floor_texture.h"
#include "tankside/core/sim/forward_camera_renderer.h"
#include "tankside/core/sim/procedural_texture.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_random.h"
#include "tankside/core/sim/simulated_trial.h"
#include "tankside/core/sim/tank_geometry.h"

namespace {

using namespace tankside::core;

Scenario paperRoom() {
  return loadScenarioFile(std::string(TANKSIDE_SOURCE_DIR) + "/resources/scenarios/paper-room.yaml");
}

// Poses along a slow turn through the room, so the walls and floor change between frames.
Pose2 poseAt(std::int64_t i) {
  const double t = static_cast<double>(i % 900) / 30.0;
  return Pose2(1.75 + 0.6 * std::cos(0.2 * t), 1.5 + 0.6 * std::sin(0.2 * t), 0.2 * t + 1.6);
}

void BM_ForwardFrame(benchmark::State& state) {
  const TankGeometry tank(paperRoom());
  ForwardCameraRenderer renderer(ForwardCameraOptions{}, tank, 1);
  std::int64_t i = 0;
  for (auto _ : state) {
    cv::Mat frame = renderer.render(poseAt(i++));
    benchmark::DoNotOptimize(frame.data);
  }
}
BENCHMARK(BM_ForwardFrame)->Unit(benchmark::kMillisecond);

void BM_DownwardFrame(benchmark::State& state) {
  const TankGeometry tank(paperRoom());
  const FloorTexture floor(FloorTextureOptions{}, tank.boundsMin(), tank.boundsMax(), 1);
  DownwardCameraRenderer renderer(DownwardCameraOptions{}, floor, 1);
  std::int64_t i = 0;
  for (auto _ : state) {
    cv::Mat frame = renderer.render(poseAt(i++));
    benchmark::DoNotOptimize(frame.data);
  }
}
BENCHMARK(BM_DownwardFrame)->Unit(benchmark::kMillisecond);

void BM_DownwardFrameMotionBlur(benchmark::State& state) {
  const TankGeometry tank(paperRoom());
  const FloorTexture floor(FloorTextureOptions{}, tank.boundsMin(), tank.boundsMax(), 1);
  DownwardCameraOptions options;
  options.motion_blur = true;
  options.exposure_s = 0.02;
  DownwardCameraRenderer renderer(options, floor, 1);
  std::int64_t i = 0;
  for (auto _ : state) {
    cv::Mat frame = renderer.render(poseAt(i++), Eigen::Vector2d(0.2, 0.0));
    benchmark::DoNotOptimize(frame.data);
  }
}
BENCHMARK(BM_DownwardFrameMotionBlur)->Unit(benchmark::kMillisecond);

// The floor's metre-wide gain field (one lattice cell of 1000 texels over 4.7 m x 4.2 m), by
// the banded resize (the baseline) and by the separable interpolation; argument 0 or 1.
void BM_LargeCellLattice(benchmark::State& state) {
  const auto how = state.range(0) == 0 ? LatticeInterpolation::kResize : LatticeInterpolation::kSeparable;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    cv::Mat field = latticeNoise(cv::Size(4700, 4200), 1000.0, 1000.0, seed++, how);
    benchmark::DoNotOptimize(field.data);
  }
  state.SetLabel(state.range(0) == 0 ? "resize (baseline)" : "separable");
}
BENCHMARK(BM_LargeCellLattice)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One second of a whole trial: 30 + 30 frames, 20 headings, 100 truth poses, the vehicle.
// Real time is 1000 ms; the target is at most 200 ms.
void BM_TrialSecond(benchmark::State& state) {
  const Scenario room = paperRoom();
  SimOptions options;
  SimulatedTrial trial(room, options);
  double until_s = 0.0;
  for (auto _ : state) {
    until_s += 1.0;
    if (until_s > room.duration_s) {
      state.SkipWithError("trial ended");
      break;
    }
    auto events = trial.runUntil(Stamp::fromSeconds(until_s));
    benchmark::DoNotOptimize(events.data());
  }
}
BENCHMARK(BM_TrialSecond)->Unit(benchmark::kMillisecond);

// Generating the whole floor of the paper room once per trial (1 mm texels): what a trial,
// and the station's demo, waits for before its first frame.
void BM_FloorTexture(benchmark::State& state) {
  const TankGeometry tank(paperRoom());
  for (auto _ : state) {
    const FloorTexture floor(FloorTextureOptions{}, tank.boundsMin(), tank.boundsMax(), 1);
    benchmark::DoNotOptimize(floor.image().data);
  }
}
BENCHMARK(BM_FloorTexture)->Unit(benchmark::kMillisecond)->Iterations(3);

// The alternative to a stored floor texture: evaluating value noise per frame pixel (three
// octaves, bilinear, hashed lattice, plus per-texel grain), with no stains or pits yet. It
// is there to show why the simulator stores the floor and warps it instead.
void BM_DownwardFrameProceduralPerPixel(benchmark::State& state) {
  const std::uint64_t seed = 1;
  auto octave = [seed](double x, double y, double cell, std::uint64_t salt) {
    const double gx = x / cell;
    const double gy = y / cell;
    const auto ix = static_cast<std::int64_t>(std::floor(gx));
    const auto iy = static_cast<std::int64_t>(std::floor(gy));
    const double fx = gx - static_cast<double>(ix);
    const double fy = gy - static_cast<double>(iy);
    const double a = latticeUniform(seed + salt, ix, iy);
    const double b = latticeUniform(seed + salt, ix + 1, iy);
    const double c = latticeUniform(seed + salt, ix, iy + 1);
    const double d = latticeUniform(seed + salt, ix + 1, iy + 1);
    return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
  };
  cv::Mat frame(480, 640, CV_8UC1);
  std::int64_t i = 0;
  for (auto _ : state) {
    const Pose2 pose = poseAt(i++);
    const double c = std::cos(pose.theta());
    const double s = std::sin(pose.theta());
    for (int v = 0; v < frame.rows; ++v) {
      auto* row = frame.ptr<std::uint8_t>(v);
      for (int u = 0; u < frame.cols; ++u) {
        const double bx = -(v - 239.5) * 0.001;
        const double by = -(u - 319.5) * 0.001;
        const double x = pose.x() + c * bx - s * by;
        const double y = pose.y() + s * bx + c * by;
        const double value = 128.0 + 14.0 * octave(x, y, 0.35, 1) + 10.0 * octave(x, y, 0.04, 2) +
                             12.0 * octave(x, y, 0.003, 3) + 20.0 * octave(x, y, 0.001, 4);
        row[u] = static_cast<std::uint8_t>(value);
      }
    }
    benchmark::DoNotOptimize(frame.data);
  }
}
BENCHMARK(BM_DownwardFrameProceduralPerPixel)->Unit(benchmark::kMillisecond);

}  // namespace

// One core, as the target says: OpenCV would otherwise spread resize and warpAffine over
// every core.
int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
