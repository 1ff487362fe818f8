// The frozen-frame preview's path from a `laser.*` edit to the overlay's geometry, one core,
// on a rendered 640x480 forward frame (a wall and a corner 1.5-3 m away): the registry set,
// the snapshot and the options built from it, the rangefinder rebuilt for the new options and
// run on the frozen frame with its diagnostics, and the overlay geometry in picture pixels.
// What it leaves out: the Qt side (the queued call to the GUI thread and the paint), which
// the station's frozen view times itself and shows in its status line.
//
// BM_RangefinderOnly is the rangefinder's measure() alone on the same frame, in the same run,
// as the baseline the preview adds to.
#include <benchmark/benchmark.h>

#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/laser/laser_preview.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/forward_camera_renderer.h"
#include "tankside/core/sim/tank_geometry.h"

#include "bench_forward_frame.h"

namespace {

using namespace tankside::core;

using tankside::bench::BenchFrame;
using tankside::bench::benchFrame;

void editToOverlay(benchmark::State& state, const char* method) {
  const BenchFrame& frame = benchFrame();
  ParameterRegistry registry;
  defineCoreParameters(registry);
  registry.setFromText("laser.method", method);
  LaserPreview preview(frame.camera.camera(), frame.image);
  std::size_t valid = 0;
  std::size_t maxima = 0;
  int step = 0;
  for (auto _ : state) {
    // Every iteration is a new value, so the rangefinder is rebuilt as after a real edit.
    registry.set("laser.threshold", 30.0 + (step++ % 20));
    const LaserPreviewResult result = preview.run(laserOptionsFrom(*registry.snapshot()));
    valid += result.scan.validCount();
    maxima += result.overlay.maxima.size();
    benchmark::DoNotOptimize(result.overlay.segments.data());
  }
  state.counters["valid_segments"] = benchmark::Counter(static_cast<double>(valid), benchmark::Counter::kAvgIterations);
  state.counters["maxima"] = benchmark::Counter(static_cast<double>(maxima), benchmark::Counter::kAvgIterations);
}

void BM_EditToOverlayRefined(benchmark::State& state) { editToOverlay(state, "refined"); }
BENCHMARK(BM_EditToOverlayRefined)->Unit(benchmark::kMillisecond);

void BM_EditToOverlayPaper(benchmark::State& state) { editToOverlay(state, "paper"); }
BENCHMARK(BM_EditToOverlayPaper)->Unit(benchmark::kMillisecond);

void BM_RangefinderOnly(benchmark::State& state) {
  const BenchFrame& frame = benchFrame();
  LaserRangefinder rangefinder(frame.camera.camera(), LaserRangefinderOptions{});
  for (auto _ : state) {
    const LaserScan scan = rangefinder.measure(frame.image);
    benchmark::DoNotOptimize(scan.segments.data());
  }
}
BENCHMARK(BM_RangefinderOnly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
