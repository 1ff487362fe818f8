// The station's history on a simulated mission log of one minute (paper-room, seed 2):
//
// BM_HistoryOfOneMinute/<checkpoint ms>: the log replayed through the pipeline worker into a
//   StateHistory, as the station does; counters: the history's own count of its bytes (MB
//   per minute of log), the process's resident memory growth over the run (MB), states and
//   checkpoints kept.
// BM_SeekThroughCheckpoint/<checkpoint ms>: a paused replay sought to a time (a fixed
//   sequence of times over the minute): from the request until the worker has re-run from
//   the nearest checkpoint to the target and published the state there.
// BM_ScrubTheHistory: the state at a time from the history (what dragging the timeline does
//   before release).
//
// Run: build/release/tests/bench/bench_state_history --benchmark_repetitions=1
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <unistd.h>

#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/pipeline/mission_log_source.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/pipeline/state_history.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/simulated_trial.h"

namespace tankside::core {
namespace {

using namespace std::chrono_literals;
constexpr double kLogSeconds = 60.0;

const std::string& minuteLog() {
  static const std::string path = [] {
    const std::filesystem::path p = std::filesystem::temp_directory_path() / "tankside-bench-minute.mcap";
    if (!std::filesystem::exists(p)) {
      SimOptions sim;
      sim.duration_s = kLogSeconds;
      sim.seed = 2;
      SimulatedTrial trial(loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"), sim);
      log::MissionRecorder recorder(p.string(), {});
      while (auto e = trial.next()) recorder.record(e->event);
      recorder.close();
    }
    return p.string();
  }();
  return path;
}

double residentMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0;
  long resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}

struct Replay {
  ParameterRegistry registry;
  std::unique_ptr<MissionLogSource> source;
  std::unique_ptr<StateHistory> history;
  std::unique_ptr<PipelineWorker> worker;

  explicit Replay(double checkpoint_s) {
    defineCoreParameters(registry);
    MissionLogSourceOptions options;
    options.rate = MissionLogSource::kMaxRate;
    source = MissionLogSource::open(minuteLog(), options);
    history = std::make_unique<StateHistory>();
    PipelineWorkerOptions worker_options;
    worker_options.checkpoint_interval_s = checkpoint_s;
    worker = std::make_unique<PipelineWorker>(*source, sensorPipelineOptionsFrom(registry),
                                              source->describe().initial_pose.value(), worker_options, &registry,
                                              history.get());
    worker->start();
  }
  void waitForEnd() const {
    while (!(source->status().ended && worker->latest() && worker->latest()->stamp.seconds() > kLogSeconds - 0.1)) {
      std::this_thread::sleep_for(20ms);
    }
  }
};

void BM_HistoryOfOneMinute(benchmark::State& state) {
  minuteLog();
  for (auto _ : state) {
    const double before_mb = residentMb();
    Replay replay(static_cast<double>(state.range(0)) / 1000.0);
    replay.waitForEnd();
    state.counters["history_MB_per_min"] = static_cast<double>(replay.history->bytes()) / 1e6 / (kLogSeconds / 60.0);
    state.counters["resident_growth_MB"] = residentMb() - before_mb;
    state.counters["states"] = static_cast<double>(replay.history->size());
    state.counters["checkpoints"] = static_cast<double>(replay.history->checkpointCount());
  }
}
BENCHMARK(BM_HistoryOfOneMinute)->Arg(5000)->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_SeekThroughCheckpoint(benchmark::State& state) {
  Replay replay(static_cast<double>(state.range(0)) / 1000.0);
  replay.waitForEnd();
  replay.source->setPaused(true);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> anywhere(1.0, kLogSeconds - 1.0);
  for (auto _ : state) {
    const Stamp target = Stamp::fromSeconds(anywhere(random));
    replay.worker->seek(target);
    while (replay.worker->catchingUp()) std::this_thread::sleep_for(std::chrono::microseconds(200));
    benchmark::DoNotOptimize(replay.history->at(target));
  }
}
BENCHMARK(BM_SeekThroughCheckpoint)->Arg(5000)->Arg(1000)->Iterations(15)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ScrubTheHistory(benchmark::State& state) {
  static Replay replay(5.0);
  replay.waitForEnd();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> anywhere(0.0, kLogSeconds);
  for (auto _ : state) benchmark::DoNotOptimize(replay.history->at(Stamp::fromSeconds(anywhere(random))));
}
BENCHMARK(BM_ScrubTheHistory)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tankside::core

BENCHMARK_MAIN();
