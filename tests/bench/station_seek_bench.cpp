// The station's seek and redraw on a recorded log (issue 14 asks <= 100 ms), through the real
// window on a display (run it under xvfb-run): the benchmarks' minute of mission log opened
// as a user would, run whole (the pre-run), then sought to a fixed sequence of times.
//
// BM_StationSeekAndRedraw/<chunk KiB>: from the seek request until the state at the target is
//   drawn on the map, its pictures (read back from the log unless the history still holds
//   them) are drawn with their overlay in both camera views, and the window has painted.
//   Checks what is drawn: the map's estimate is the state's, the pictures and the overlay
//   carry the state's stamps. The log is the minute rewritten with chunks of the writer's
//   size now and of the former 1 MiB.
//
// Run (one command line): xvfb-run -a -s "-screen 0 1600x1000x24 -nolisten tcp"
//        nice build/release/tests/bench/bench_station_seek --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <random>

#include <QApplication>
#include <QElapsedTimer>
#include <QTemporaryDir>

#include "bench_minute_log.h"
#include "camera_view.h"
#include "main_window.h"
#include "map_view.h"
#include "station_controller.h"
#include "station_parameters.h"
#include "tankside/core/logging/logger.h"
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::gui {
namespace {

bool processUntil(const std::function<bool()>& done, int timeout_ms) {
  QElapsedTimer timer;
  timer.start();
  while (!done()) {
    if (timer.elapsed() > timeout_ms) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 1);
  }
  return true;
}

void BM_StationSeekAndRedraw(benchmark::State& state) {
  const std::string log = core::minuteLogWithChunks(static_cast<std::uint64_t>(state.range(0)) << 10);
  QTemporaryDir dir;
  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  defineStationParameters(registry);
  core::Logger logger;
  MainWindow window(registry, logger, dir.filePath("layout.ini"));
  window.resize(1400, 900);
  window.show();
  if (!window.openLog(QString::fromStdString(log))) {
    state.SkipWithError(window.messageText().toStdString().c_str());
    return;
  }
  StationController& station = *window.controller();
  station.setPaused(true);
  if (!processUntil([&] { return !station.worker()->runProgress().running && station.history().lastStamp(); },
                    600000)) {
    state.SkipWithError("the pre-run did not end within 10 minutes");
    return;
  }
  std::mt19937 random(7);
  std::uniform_real_distribution<double> anywhere(1.0, core::kLogSeconds - 1.0);
  for (auto _ : state) {
    const core::Stamp target = core::Stamp::fromSeconds(anywhere(random));
    station.seek(target);
    station.tickNow();
    const core::StationStatePtr shown = station.shownState();
    const bool drawn = processUntil([&] {
      station.tickNow();
      return station.drawnForward() && station.drawnForward()->header.capture == shown->forward_stamp &&
             station.drawnDownward() && station.drawnDownward()->header.capture == shown->downward_stamp;
    }, 5000);
    QCoreApplication::processEvents();  // the coalesced map render and the repaints
    window.repaint();
    if (!drawn || window.forwardCamera()->frameStamp() != shown->forward_stamp ||
        window.forwardCamera()->overlayStamp() != shown->forward_stamp ||
        window.mapView()->drawnEstimate()->translation() != shown->snapshot->world_from_body.translation()) {
      state.SkipWithError("what is drawn is not the state at the target");
      break;
    }
  }
  state.counters["states"] = static_cast<double>(station.history().size());
}
BENCHMARK(BM_StationSeekAndRedraw)
    ->Arg(static_cast<std::int64_t>(core::log::McapWriterOptions().chunk_size_bytes >> 10))
    ->Arg(1024)
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace tankside::gui

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
