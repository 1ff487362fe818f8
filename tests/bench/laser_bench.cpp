// The rangefinder's cost per 640x480 forward frame, one core: the whole pipeline including
// undistortion, for the refined (default) method and the seed paper's, against the paper's
// own order of work, cv::remap of the whole frame followed by extraction on the result
// (the same extraction, run with a distortion-free camera so that it reads the remapped
// pixels directly). All on the same rendered frame: a wall and a corner 1.5-3 m away.
#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "tankside/core/laser/laser_rangefinder.h"
#include "tankside/core/sim/forward_camera_renderer.h"
#include "tankside/core/sim/tank_geometry.h"

#include "bench_forward_frame.h"

namespace {

using namespace tankside::core;

using tankside::bench::BenchFrame;
using tankside::bench::benchFrame;

// cv::remap's maps for the whole frame (fixed-point, as fast as remap goes), made once.
std::pair<cv::Mat, cv::Mat> undistortionMaps(const BenchFrame& frame) {
  const CameraIntrinsics& k = frame.camera.intrinsics;
  const PlumbBobDistortion& d = frame.camera.distortion;
  const cv::Matx33d K(k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0);
  const cv::Vec<double, 5> D(d.k1, d.k2, d.p1, d.p2, d.k3);
  std::pair<cv::Mat, cv::Mat> maps;
  cv::initUndistortRectifyMap(K, D, cv::Mat(), K, frame.image.size(), CV_16SC2, maps.first, maps.second);
  return maps;
}

void runRangefinder(benchmark::State& state, LaserMethod method) {
  const BenchFrame& frame = benchFrame();
  LaserRangefinderOptions options;
  options.method = method;
  LaserRangefinder rangefinder(frame.camera.camera(), options);
  std::size_t valid = 0;
  for (auto _ : state) {
    const LaserScan scan = rangefinder.measure(frame.image);
    valid = scan.validCount();
    benchmark::DoNotOptimize(valid);
  }
  state.counters["valid_segments"] = static_cast<double>(valid);
}

void BM_RangefinderRefined(benchmark::State& state) { runRangefinder(state, LaserMethod::kRefined); }
BENCHMARK(BM_RangefinderRefined)->Unit(benchmark::kMicrosecond);

void BM_RangefinderPaper(benchmark::State& state) { runRangefinder(state, LaserMethod::kPaper); }
BENCHMARK(BM_RangefinderPaper)->Unit(benchmark::kMicrosecond);

// The paper's order: undistort every pixel with cv::remap (maps computed once, outside the
// loop, as one would), then extract from the undistorted frame.
void runRemapThenExtract(benchmark::State& state, LaserMethod method) {
  const BenchFrame& frame = benchFrame();
  const auto [map_x, map_y] = undistortionMaps(frame);
  LaserRangefinderOptions options;
  options.method = method;
  LaserRangefinder rangefinder(CameraModel(frame.camera.intrinsics, PlumbBobDistortion{}), options);
  cv::Mat undistorted;
  std::size_t valid = 0;
  for (auto _ : state) {
    cv::remap(frame.image, undistorted, map_x, map_y, cv::INTER_LINEAR);
    const LaserScan scan = rangefinder.measure(undistorted);
    valid = scan.validCount();
    benchmark::DoNotOptimize(valid);
  }
  state.counters["valid_segments"] = static_cast<double>(valid);
}

void BM_RemapThenExtractRefined(benchmark::State& state) { runRemapThenExtract(state, LaserMethod::kRefined); }
BENCHMARK(BM_RemapThenExtractRefined)->Unit(benchmark::kMicrosecond);

void BM_RemapThenExtractPaper(benchmark::State& state) { runRemapThenExtract(state, LaserMethod::kPaper); }
BENCHMARK(BM_RemapThenExtractPaper)->Unit(benchmark::kMicrosecond);

// The undistortion step alone, both ways: the whole frame by remap, or the sampled pixels.
void BM_RemapWholeFrame(benchmark::State& state) {
  const BenchFrame& frame = benchFrame();
  const auto [map_x, map_y] = undistortionMaps(frame);
  cv::Mat undistorted;
  for (auto _ : state) {
    cv::remap(frame.image, undistorted, map_x, map_y, cv::INTER_LINEAR);
    benchmark::DoNotOptimize(undistorted.data);
  }
}
BENCHMARK(BM_RemapWholeFrame)->Unit(benchmark::kMicrosecond);

// The refined method's undistorted sampling alone: exactly the columns and rows that the
// default rangefinder reads (its own sampler), without the line search.
void BM_SampleColumnsOnly(benchmark::State& state) {
  const BenchFrame& frame = benchFrame();
  const LaserRangefinder rangefinder(frame.camera.camera(), LaserRangefinderOptions{});
  const UndistortedColumnSampler& sampler = rangefinder.sampler();
  std::vector<float> green;
  for (auto _ : state) {
    sampler.sampleGreen(frame.image, green);
    benchmark::DoNotOptimize(green.data());
  }
  state.counters["columns"] = sampler.columnCount();
  state.counters["rows"] = sampler.rowCount();
}
BENCHMARK(BM_SampleColumnsOnly)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
