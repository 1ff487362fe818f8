// The station's history on a simulated mission log of one minute (paper-room, seed 2), run
// as the station runs a replay: the source held, the pipeline worker running over the whole
// log at once (the pre-run) into a StateHistory.
//
// BM_HistoryOfOneMinute/<checkpoint ms>/<picture window ms>/<filter>/<cloud interval ms>: the
//   history after the pre-run. 5000/2000 is the old station (a checkpoint, a copy of the pipeline, every 5 s of
//   log; pictures kept for 2 s), 0/500 the station now for a mission log (no checkpoints: a
//   seek back is a lookup; pictures kept for 0.5 s, older ones read back from the log);
//   filter 0 is EKF SLAM (the default), 1 FastSLAM (1000 particles); cloud interval 0 keeps
//   FastSLAM's particle cloud in every state (the station before), 500 one cloud per 0.5 s of
//   log outside the picture window (the station now; every state keeps its pose). Counters:
//   the history's own count of its bytes per minute of log (history_bytes_per_min, history_MB_per_min) and by kind (states without
//   pictures, pictures of the picture window, track, checkpoints, in MB), the process's
//   resident memory growth over the run, the states and checkpoints kept.
// BM_SeekThroughCheckpoint/5000: the old station's seek (the baseline): a paused replay
//   sought to a time (a fixed sequence of times over the minute), from the request until the
//   worker has re-run from the nearest checkpoint to the target and published the state there.
// BM_StationSeek/<chunk KiB>: the station's seek now, over the same times: from the request until the
//   state at the target and its pictures are in hand, the pictures read back from the log
//   (PictureRecall, on its own thread, as the station does) unless the state still holds
//   them. Checks that the pictures are the ones the state was computed from. The log is the
//   same minute rewritten with chunks of the writer's size now and of the former 1 MiB.
// BM_ScrubTheHistory: the state at a time from the history alone.
//
// Run: nice build/release/tests/bench/bench_state_history --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <thread>
#include <unistd.h>

#include "bench_minute_log.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mcap_writer.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/pipeline/mission_log_source.h"
#include "tankside/core/pipeline/picture_recall.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/pipeline/state_history.h"

namespace tankside::core {
namespace {

using namespace std::chrono_literals;

double residentMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0;
  long resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}

// The station's replay: the source held, the worker run over the whole log.
struct Replay {
  ParameterRegistry registry;
  std::unique_ptr<MissionLogSource> source;
  std::unique_ptr<StateHistory> history;
  std::unique_ptr<PipelineWorker> worker;

  explicit Replay(double checkpoint_s, double picture_window_s = 0.5, const std::string& filter = "ekf",
                  double cloud_interval_s = StateHistoryOptions().cloud_interval_s) {
    defineCoreParameters(registry);
    registry.applyAssignment("slam.filter=" + filter);
    MissionLogSourceOptions options;
    options.start_paused = true;
    source = MissionLogSource::open(minuteLog(), options);
    StateHistoryOptions history_options;
    history_options.picture_window_s = picture_window_s;
    history_options.cloud_interval_s = cloud_interval_s;
    history = std::make_unique<StateHistory>(history_options);
    PipelineWorkerOptions worker_options;
    worker_options.checkpoint_interval_s = checkpoint_s;
    worker = std::make_unique<PipelineWorker>(*source, sensorPipelineOptionsFrom(registry),
                                              source->describe().initial_pose.value(), worker_options, &registry,
                                              history.get());
    worker->start();
    worker->runTo();
  }
  void waitForEnd() const {
    while (!(source->status().ended && !worker->runProgress().running && worker->latest() &&
             worker->latest()->stamp.seconds() > kLogSeconds - 0.1)) {
      std::this_thread::sleep_for(20ms);
    }
  }
};

// One pre-run without checkpoints, shared by the lookups below.
Replay& stationReplay() {
  static Replay replay(0.0);
  replay.waitForEnd();
  return replay;
}

void BM_HistoryOfOneMinute(benchmark::State& state) {
  minuteLog();
  for (auto _ : state) {
    const double before_mb = residentMb();
    Replay replay(static_cast<double>(state.range(0)) / 1000.0, static_cast<double>(state.range(1)) / 1000.0,
                  state.range(2) == 0 ? "ekf" : "fastslam", static_cast<double>(state.range(3)) / 1000.0);
    replay.waitForEnd();
    state.SetLabel(state.range(2) == 0 ? "ekf" : "fastslam");
    const double minutes = replay.history->lastStamp()->seconds() / 60.0;
    const StateHistory::Usage usage = replay.history->usage();
    state.counters["history_bytes_per_min"] = static_cast<double>(replay.history->bytes()) / minutes;
    state.counters["history_MB_per_min"] = static_cast<double>(replay.history->bytes()) / 1e6 / minutes;
    state.counters["states_MB"] = static_cast<double>(usage.states) / 1e6;
    state.counters["pictures_MB"] = static_cast<double>(usage.pictures) / 1e6;
    state.counters["track_MB"] = static_cast<double>(usage.track) / 1e6;
    state.counters["checkpoints_MB"] = static_cast<double>(usage.checkpoints) / 1e6;
    state.counters["resident_growth_MB"] = residentMb() - before_mb;
    state.counters["states"] = static_cast<double>(replay.history->size());
    state.counters["checkpoints"] = static_cast<double>(replay.history->checkpointCount());
  }
}
BENCHMARK(BM_HistoryOfOneMinute)
    ->Args({5000, 2000, 0, 500})
    ->Args({0, 500, 0, 500})
    ->Args({0, 500, 1, 0})
    ->Args({0, 500, 1, 500})
    ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_SeekThroughCheckpoint(benchmark::State& state) {
  Replay replay(static_cast<double>(state.range(0)) / 1000.0, 2.0);
  replay.waitForEnd();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> anywhere(1.0, kLogSeconds - 1.0);
  for (auto _ : state) {
    const Stamp target = Stamp::fromSeconds(anywhere(random));
    replay.worker->seek(target);
    while (replay.worker->catchingUp()) std::this_thread::sleep_for(std::chrono::microseconds(200));
    const StationStatePtr at = replay.history->at(target);
    if (!at || !at->forward) state.SkipWithError("the re-run left no state with its picture at the target");
    benchmark::DoNotOptimize(at);
  }
}
BENCHMARK(BM_SeekThroughCheckpoint)->Arg(5000)->Iterations(15)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StationSeek(benchmark::State& state) {
  Replay& replay = stationReplay();
  const std::string log = minuteLogWithChunks(static_cast<std::uint64_t>(state.range(0)) << 10);
  PictureRecall recall(log);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> anywhere(1.0, kLogSeconds - 1.0);
  std::int64_t read_back = 0;
  for (auto _ : state) {
    const Stamp target = Stamp::fromSeconds(anywhere(random));
    const StationStatePtr at = replay.history->at(target);
    std::shared_ptr<const ForwardFrame> forward = at->forward;
    std::shared_ptr<const DownwardFrame> downward = at->downward;
    if (!forward || !downward) {
      const PictureRequest request{forward ? std::nullopt : at->forward_stamp,
                                   downward ? std::nullopt : at->downward_stamp};
      recall.request(request);
      std::optional<RecalledPictures> pictures;
      while (!(pictures = recall.take())) std::this_thread::sleep_for(std::chrono::microseconds(100));
      if (!forward) forward = pictures->forward;
      if (!downward) downward = pictures->downward;
      ++read_back;
    }
    if (!forward || forward->header.capture != at->forward_stamp || !downward ||
        downward->header.capture != at->downward_stamp) {
      state.SkipWithError("the pictures at the target are not the state's own");
      break;
    }
    benchmark::DoNotOptimize(forward);
  }
  state.counters["read_back_from_log"] = static_cast<double>(read_back);
  state.counters["log_MB"] = static_cast<double>(std::filesystem::file_size(log)) / 1e6;
  state.counters["chunks"] = static_cast<double>(log::McapReader::open(log).index().chunks.size());
}
// The pictures read back from the log with the writer's chunks now and the former 1 MiB ones.
BENCHMARK(BM_StationSeek)->Arg(static_cast<std::int64_t>(log::McapWriterOptions().chunk_size_bytes >> 10))->Arg(1024)->Iterations(40)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ScrubTheHistory(benchmark::State& state) {
  const Replay& replay = stationReplay();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> anywhere(0.0, kLogSeconds);
  for (auto _ : state) benchmark::DoNotOptimize(replay.history->at(Stamp::fromSeconds(anywhere(random))));
}
BENCHMARK(BM_ScrubTheHistory)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tankside::core

BENCHMARK_MAIN();
