#include "tankside/core/pipeline/pipeline_worker.h"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <sstream>
#include <thread>
#include <type_traits>
#include <variant>

#include <gtest/gtest.h>

#include "../sim/sim_test_scenarios.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "pipeline_test_log.h"
#include "tankside/core/pipeline/mission_log_source.h"
#include "tankside/core/pipeline/simulated_trial_source.h"
#include "tankside/core/pipeline/state_history.h"
#include "tankside/core/sim/sim_parameters.h"

namespace tankside::core {
namespace {

using namespace std::chrono_literals;

// Waits (at most a minute) until the worker has published a state that satisfies `done`.
template <typename F>
StationStatePtr waitFor(const PipelineWorker& worker, F done) {
  for (int i = 0; i < 6000; ++i) {
    if (const StationStatePtr s = worker.latest(); s && done(*s)) return s;
    EXPECT_TRUE(worker.error().empty()) << worker.error();
    std::this_thread::sleep_for(10ms);
  }
  return nullptr;
}

SimOptions cleanSim(double duration_s) {
  SimOptions sim = SimOptions::clean();
  sim.duration_s = duration_s;
  return sim;
}

SimulatedTrialSourceOptions pulledOptions() {
  SimulatedTrialSourceOptions pulled;
  pulled.real_time = false;
  return pulled;
}

// The paper's room as one pulled trial (clean sensors, nothing dropped), and the core parameters.
struct PulledTrial {
  Scenario scenario = test::bundledScenario("paper-room");
  SimOptions sim;
  SimulatedTrialSource source;
  ParameterRegistry registry;
  explicit PulledTrial(double duration_s) : sim(cleanSim(duration_s)), source(scenario, sim, pulledOptions()) {
    defineCoreParameters(registry);
  }
};

struct HeadlessRun {
  Pose2 final_pose;
  std::uint64_t events = 0;
};

// The log run as tankside-cli slam runs it: headless, unpaced, on the calling thread.
HeadlessRun headlessRun(const std::string& path, const SensorPipelineOptions& options, const Pose2& start) {
  MissionLogSourceOptions unpaced;
  unpaced.paced = false;
  auto source = MissionLogSource::open(path, unpaced);
  PipelineWorkerOptions headless;
  headless.publish = false;
  PipelineWorker cli(*source, options, start, headless);
  cli.runToEnd();
  return {cli.pipeline().runner().filter().pose(), cli.pipeline().steps()};
}

TEST(PipelineWorker, PublishesFrameCoherentStatesFromTheSimulatedTrial) {
  PulledTrial trial(3.0);
  SimulatedTrialSource& source = trial.source;
  SensorPipelineOptions options = sensorPipelineOptionsFrom(trial.registry);
  options.perception.forward_camera = trial.sim.forward.camera();
  StateHistory history;
  PipelineWorkerOptions worker_options;
  worker_options.queue_capacity = 10000;
  PipelineWorker worker(source, options, trial.scenario.start, worker_options, &trial.registry, &history);
  worker.start();
  ASSERT_TRUE(waitFor(worker, [&](const StationState&) { return source.status().ended; }));
  worker.stop();
  const std::vector<StationStatePtr> states = worker.takePublished();
  ASSERT_GT(states.size(), 80u);  // one per forward frame (30 Hz) at least
  std::size_t with_lines = 0;
  for (const StationStatePtr& s : states) {
    ASSERT_TRUE(s->snapshot);
    EXPECT_EQ(s->snapshot->stamp, s->stamp);
    if (s->forward) {
      ASSERT_TRUE(s->laser);
      EXPECT_EQ(s->laser_stamp, s->forward->header.capture);
      EXPECT_EQ(s->laser->segments.size(), 23u);
      EXPECT_GT(s->snapshot->diagnostics.laser_ms, 0.0);
    }
    if (s->downward) {
      ASSERT_TRUE(s->vo.has_value());
      EXPECT_EQ(s->vo->header.capture, s->downward->header.capture);
    }
    with_lines += s->snapshot->lines.empty() ? 0 : 1;
  }
  EXPECT_GT(with_lines, 10u);
  const StationStatePtr last = states.back();
  EXPECT_EQ(last->counters.dropped_frames, 0u);  // a pulled trial drops nothing
  EXPECT_EQ(last->counters.states_overflowed, 0u);
  EXPECT_EQ(history.newest(), last);
  // Each corner that reached the filter carries its association, as the links do.
  bool linked = false;
  for (const StationStatePtr& s : states) linked = linked || !s->snapshot->links.empty();
  EXPECT_TRUE(linked);
}

// One line per event: its kind, capture stamp, sequence and payload, so that two lists are
// equal only when the same events came in the same order.
std::string fingerprint(const SensorEvent& event) {
  std::ostringstream out;
  out.precision(17);
  const EventHeader& h = headerOf(event);
  out << eventKindName(event) << ' ' << h.capture.nanoseconds() << ' ' << h.sequence;
  std::visit(
      [&out](const auto& e) {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, HeadingMeasurement>) {
          out << ' ' << e.heading_rad << ' ' << e.sigma_rad;
        } else if constexpr (std::is_same_v<T, VelocityOdometry>) {
          out << ' ' << e.forward_mps << ' ' << e.yaw_rate_radps;
        } else if constexpr (std::is_same_v<T, PoseDeltaOdometry>) {
          out << ' ' << e.previous_from_current.x() << ' ' << e.previous_from_current.y() << ' '
              << e.previous_from_current.theta();
        } else if constexpr (std::is_same_v<T, TranslationOdometry>) {
          out << ' ' << e.delta_m.x() << ' ' << e.delta_m.y();
        } else if constexpr (std::is_same_v<T, LandmarkSightings>) {
          for (const LandmarkSighting& l : e.sightings) out << ' ' << l.range_m << ' ' << l.bearing_rad;
        } else if constexpr (std::is_same_v<T, GroundTruthPose>) {
          out << ' ' << e.world_from_body.x() << ' ' << e.world_from_body.y() << ' ' << e.world_from_body.theta();
        } else if constexpr (std::is_same_v<T, GroundTruthLandmark>) {
          out << ' ' << e.id << ' ' << e.position_m.x() << ' ' << e.position_m.y();
        } else if constexpr (std::is_same_v<T, RangeScanEvent>) {
          out << ' ' << e.scan.readings.size();
        } else if constexpr (std::is_same_v<T, PilotCommand>) {
          out << ' ' << e.surge << ' ' << e.sway << ' ' << e.yaw_rate;
        }
      },
      event);
  return out.str();
}

bool isFrame(const SensorEvent& event) {
  return std::holds_alternative<ForwardFrame>(event) || std::holds_alternative<DownwardFrame>(event);
}

// Every non-frame event of `source` pulled directly, up to its end or its first restart.
std::vector<std::string> nonFrameEventsOf(EventSource& source) {
  std::vector<std::string> events;
  for (;;) {
    SourceItem item = source.next(std::chrono::milliseconds(1000));
    if (item.kind == SourceItem::Kind::kEnd || item.kind == SourceItem::Kind::kRestart) break;
    if (item.kind == SourceItem::Kind::kEvent && !isFrame(*item.event)) events.push_back(fingerprint(*item.event));
  }
  return events;
}

// What the worker's thread handed to the pipeline, as it did: the non-frame events and how
// many events the pipeline had processed when the observer saw each.
struct ObservedEvents {
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<std::string> non_frame;    // guarded by mutex
  std::uint64_t out_of_step = 0;         // guarded by mutex: the pipeline's count disagreed
  std::uint64_t seen = 0;                // guarded by mutex

  PipelineWorker::EventObserver observer() {
    return [this](const SensorEvent& event, const SensorPipeline& pipeline) {
      const std::lock_guard lock(mutex);
      ++seen;
      if (pipeline.steps() != seen) ++out_of_step;
      if (!isFrame(event)) non_frame.push_back(fingerprint(event));
      arrived.notify_all();
    };
  }
  // Waits until `count` non-frame events arrived; the minute is a bound for a broken worker,
  // not a pace the test relies on.
  bool waitForNonFrame(std::size_t count) {
    std::unique_lock lock(mutex);
    return arrived.wait_for(lock, std::chrono::minutes(1), [&] { return non_frame.size() >= count; });
  }
};

// Waits until a recorded source has handed out its end: the worker pulls it only after it
// processed every event before it.
bool waitForEnd(const EventSource& source) {
  for (int i = 0; i < 6000; ++i) {
    if (source.status().ended) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

TEST(PipelineWorker, EveryNonFrameEventOfAPulledTrialReachesThePipelineInOrder) {
  PulledTrial reference(1.0);
  const std::vector<std::string> expected = nonFrameEventsOf(reference.source);
  ASSERT_GT(expected.size(), 100u);

  PulledTrial trial(1.0);
  SimulatedTrialSource& source = trial.source;
  PipelineWorker worker(source, sensorPipelineOptionsFrom(trial.registry), trial.scenario.start, {}, &trial.registry);
  ObservedEvents observed;
  worker.start(observed.observer());
  ASSERT_TRUE(waitForEnd(source)) << worker.error();
  worker.stop();
  const std::lock_guard lock(observed.mutex);
  EXPECT_EQ(observed.non_frame, expected);
  EXPECT_EQ(observed.out_of_step, 0u);
  EXPECT_EQ(worker.pipeline().steps(), observed.seen);
}

TEST(PipelineWorker, EveryNonFrameEventOfALiveTrialReachesThePipelineInOrderWhileFramesAreDropped) {
  // The demo's way: the trial runs at its own pace on its own thread and a frame that waited
  // too long is replaced; headings, truth and the rest must all come through, in order, the
  // same as a pulled trial of the same seed gives them.
  PulledTrial reference(1.0);
  const std::vector<std::string> expected = nonFrameEventsOf(reference.source);
  ASSERT_GT(expected.size(), 100u);

  SimulatedTrialSourceOptions live;
  live.real_time = true;
  live.speed = 4.0;
  SimulatedTrialSource source(reference.scenario, reference.sim, live);
  PipelineWorker worker(source, sensorPipelineOptionsFrom(reference.registry), reference.scenario.start, {},
                        &reference.registry);
  ObservedEvents observed;
  worker.start(observed.observer());
  const bool all = observed.waitForNonFrame(expected.size());
  worker.stop();
  const std::lock_guard lock(observed.mutex);
  ASSERT_TRUE(all) << worker.error() << "; " << observed.non_frame.size() << " of " << expected.size() << " arrived";
  // The next lap may have begun meanwhile: the first lap's events are compared.
  ASSERT_GE(observed.non_frame.size(), expected.size());
  const std::vector<std::string> first_lap(observed.non_frame.begin(),
                                           observed.non_frame.begin() + static_cast<std::ptrdiff_t>(expected.size()));
  EXPECT_EQ(first_lap, expected);
  EXPECT_EQ(source.status().queue_overflows, 0u);
}

TEST(PipelineWorker, EveryNonFrameEventOfAMissionLogReachesThePipelineInOrder) {
  const std::string path = test::simulatedMissionLog("every-event", 3.0, 17);
  MissionLogSourceOptions unpaced;
  unpaced.paced = false;
  auto reference_source = MissionLogSource::open(path, unpaced);
  const std::vector<std::string> expected = nonFrameEventsOf(*reference_source);
  ASSERT_GT(expected.size(), 100u);

  auto source = MissionLogSource::open(path, unpaced);
  ParameterRegistry registry;
  defineCoreParameters(registry);
  PipelineWorker worker(*source, sensorPipelineOptionsFrom(registry), source->describe().initial_pose.value(), {},
                        &registry);
  ObservedEvents observed;
  worker.start(observed.observer());
  ASSERT_TRUE(waitForEnd(*source)) << worker.error();
  worker.stop();
  const std::lock_guard lock(observed.mutex);
  EXPECT_EQ(observed.non_frame, expected);
  EXPECT_EQ(observed.out_of_step, 0u);
}

TEST(PipelineWorker, TheQueueOfStatesIsBoundedAndCountsWhatNoOneTook) {
  PulledTrial trial(1.0);
  SimulatedTrialSource& source = trial.source;
  PipelineWorkerOptions worker_options;
  worker_options.queue_capacity = 5;
  PipelineWorker worker(source, sensorPipelineOptionsFrom(trial.registry), trial.scenario.start, worker_options);
  worker.start();
  ASSERT_TRUE(waitFor(worker, [&](const StationState&) { return source.status().ended; }));
  worker.stop();
  const PipelineCounters counters = worker.counters();
  const std::vector<StationStatePtr> kept = worker.takePublished();
  EXPECT_EQ(kept.size(), 5u);
  // One per forward frame, one after the first event and one at the end.
  EXPECT_EQ(counters.states_overflowed + 5, counters.forward_frames + 2);
}

TEST(PipelineWorker, ARefusedFilterSettingLeavesLiveLaserEditsWorking) {
  PulledTrial trial(60.0);
  ParameterRegistry& registry = trial.registry;
  PipelineWorker worker(trial.source, sensorPipelineOptionsFrom(registry), trial.scenario.start, {}, &registry);
  worker.start();
  ASSERT_TRUE(waitFor(worker, [](const StationState& s) { return s.snapshot->diagnostics.valid_segments > 15; }));
  // Each value alone is in range, the pair is not: the filter refuses it.
  registry.set("fastslam.gate_probability", 0.99999);
  const StationStatePtr refused = waitFor(worker, [](const StationState& s) { return s.refusals.count("slam") > 0; });
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->refusals.at("slam").find("fastslam.gate_probability"), std::string::npos)
      << refused->refusals.at("slam");
  EXPECT_EQ(refused->refusals.count("laser"), 0u);
  // The fields the refusal names, each with the module's reason.
  EXPECT_EQ(refused->refused_parameters.count("fastslam.gate_probability"), 1u);
  EXPECT_EQ(refused->refused_parameters.count("fastslam.new_landmark_probability"), 1u);
  EXPECT_EQ(refused->refused_parameters.count("ekf.gate_probability"), 0u);
  EXPECT_EQ(refused->refused_parameters.size(), 2u);
  // Nothing beyond 0.5 m (the nearest wall is over 0.5 m away): no reading is valid from now on.
  registry.set("laser.max_depth_m", 0.5);
  ASSERT_TRUE(waitFor(worker, [](const StationState& s) {
    const auto& readings = s.snapshot->scan.readings;
    return s.forward && !readings.empty() && s.refusals.count("slam") > 0 &&
           std::none_of(readings.begin(), readings.end(), [](const RangeReading& r) { return r.valid; });
  }));
  // A pair that does not fit together is refused for the laser alone.
  registry.set("laser.min_depth_m", 0.6);
  const StationStatePtr both = waitFor(worker, [](const StationState& s) { return s.refusals.count("laser") > 0; });
  ASSERT_TRUE(both);
  EXPECT_EQ(both->refusals.count("vo"), 0u);
  worker.stop();
}

TEST(PipelineWorker, ASeekReRunsFromACheckpointToTheNumbersOfAnUninterruptedRun) {
  const std::string path = test::simulatedMissionLog("seek", 8.0, 11);
  ParameterRegistry registry;
  defineCoreParameters(registry);
  SensorPipelineOptions options = sensorPipelineOptionsFrom(registry);

  const Pose2 start = MissionLogSource::open(path)->describe().initial_pose.value();
  const HeadlessRun cli = headlessRun(path, options, start);
  const Pose2& final_pose = cli.final_pose;
  const std::uint64_t events = cli.events;

  // The station's way: on a thread, into a history with a checkpoint every second.
  MissionLogSourceOptions unpaced;
  unpaced.paced = false;
  auto source = MissionLogSource::open(path, unpaced);
  StateHistory history;
  PipelineWorkerOptions station;
  station.checkpoint_interval_s = 1.0;
  PipelineWorker worker(*source, options, start, station, nullptr, &history);
  worker.start();
  ASSERT_TRUE(waitFor(worker, [&](const StationState& s) { return s.step == events; }));
  EXPECT_EQ(worker.latest()->snapshot->world_from_body.translation(), final_pose.translation());
  EXPECT_EQ(worker.latest()->snapshot->world_from_body.theta(), final_pose.theta());
  EXPECT_GE(history.checkpointCount(), 7u);
  const StationStatePtr before = history.at(Stamp::fromSeconds(4.5));
  ASSERT_TRUE(before);

  worker.seek(Stamp::fromSeconds(4.5));
  ASSERT_TRUE(waitFor(worker, [&](const StationState& s) {
    return worker.counters().seeks == 1 && !worker.catchingUp() && s.step == events;
  }));
  const StationStatePtr again = history.at(Stamp::fromSeconds(4.5));
  ASSERT_TRUE(again);
  EXPECT_NE(again, before);  // re-run, not kept
  EXPECT_EQ(again->stamp, before->stamp);
  EXPECT_EQ(again->snapshot->world_from_body.translation(), before->snapshot->world_from_body.translation());
  EXPECT_EQ(again->snapshot->pose_covariance, before->snapshot->pose_covariance);
  EXPECT_EQ(worker.latest()->snapshot->world_from_body.translation(), final_pose.translation());
  worker.stop();
}

// The station's replay: the source held, the worker run only as far as asked.
struct HeldReplay {
  std::unique_ptr<MissionLogSource> source;
  StateHistory history;
  std::unique_ptr<PipelineWorker> worker;
  HeldReplay(const std::string& path, const SensorPipelineOptions& options, const Pose2& start) {
    MissionLogSourceOptions held;
    held.start_paused = true;
    source = MissionLogSource::open(path, held);
    PipelineWorkerOptions station;
    station.checkpoint_interval_s = 0.0;
    worker = std::make_unique<PipelineWorker>(*source, options, start, station, nullptr, &history);
    worker->start();
  }
  bool waitUntilRunEnds() const {
    for (int i = 0; i < 6000; ++i) {
      if (!worker->runProgress().running && !worker->catchingUp()) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
};

// A 6 s simulated mission log with the default options, its start and its headless run: what
// a held replay of it is compared with.
struct LoggedTrial {
  std::string path;
  SensorPipelineOptions options;
  Pose2 start;
  HeadlessRun cli;
  explicit LoggedTrial(const std::string& name) : path(test::simulatedMissionLog(name, 6.0, 13)) {
    ParameterRegistry registry;
    defineCoreParameters(registry);
    options = sensorPipelineOptionsFrom(registry);
    start = MissionLogSource::open(path)->describe().initial_pose.value();
    cli = headlessRun(path, options, start);
  }
};

TEST(PipelineWorker, ARunToATimeHoldsThereAndCarriesOnToTheNumbersOfAnUninterruptedRun) {
  const LoggedTrial trial("run-to");
  const HeadlessRun& cli = trial.cli;
  HeldReplay replay(trial.path, trial.options, trial.start);
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(replay.worker->counters().events, 0u);  // held: nothing runs until asked
  replay.worker->runTo(Stamp::fromSeconds(3.0));
  ASSERT_TRUE(waitFor(*replay.worker, [](const StationState& s) { return s.stamp.seconds() > 2.9; }));
  ASSERT_TRUE(replay.waitUntilRunEnds());
  const StationStatePtr at3 = replay.worker->latest();  // every event captured before 3 s
  EXPECT_LT(at3->stamp.seconds(), 3.0);
  EXPECT_GT(at3->stamp.seconds(), 2.9);
  EXPECT_EQ(replay.worker->runProgress().to, Stamp::fromSeconds(3.0));
  EXPECT_EQ(replay.worker->runProgress().fraction(), 1.0);
  std::this_thread::sleep_for(150ms);
  EXPECT_EQ(replay.worker->latest(), at3);  // held again
  const std::size_t kept = replay.history.size();

  replay.worker->runTo();  // to the end
  ASSERT_TRUE(waitFor(*replay.worker, [&](const StationState& s) { return s.step == cli.events; }));
  ASSERT_TRUE(replay.waitUntilRunEnds());
  EXPECT_EQ(replay.worker->latest()->snapshot->world_from_body.translation(), cli.final_pose.translation());
  EXPECT_EQ(replay.worker->latest()->snapshot->world_from_body.theta(), cli.final_pose.theta());
  // What was run stays as it was (the same snapshot, its pictures let go since): carried on,
  // never re-run, no checkpoint taken.
  EXPECT_EQ(replay.history.at(at3->stamp)->snapshot, at3->snapshot);
  EXPECT_GT(replay.history.size(), kept);
  EXPECT_EQ(replay.worker->counters().seeks, 0u);
  EXPECT_EQ(replay.worker->counters().restarts, 0u);
  EXPECT_EQ(replay.history.checkpointCount(), 0u);
}

TEST(PipelineWorker, ACancelledRunStopsWhereItIsAndLosesNothing) {
  const LoggedTrial trial("run-cancel");
  const HeadlessRun& cli = trial.cli;
  HeldReplay replay(trial.path, trial.options, trial.start);
  replay.worker->runTo();
  ASSERT_TRUE(waitFor(*replay.worker, [](const StationState& s) { return s.stamp.seconds() > 1.0; }));
  replay.worker->cancelRun();
  ASSERT_TRUE(replay.waitUntilRunEnds());
  const StationStatePtr where = replay.worker->latest();
  const std::size_t kept = replay.history.size();
  EXPECT_LT(where->stamp.seconds(), 5.0);
  EXPECT_GT(replay.worker->runProgress().fraction(), 0.1);
  EXPECT_LT(replay.worker->runProgress().fraction(), 0.9);
  std::this_thread::sleep_for(150ms);
  EXPECT_EQ(replay.worker->latest(), where);
  EXPECT_EQ(replay.history.size(), kept);
  EXPECT_EQ(replay.history.newest(), where);

  replay.worker->runTo();  // carried on from where it stopped, to the numbers of one run
  ASSERT_TRUE(waitFor(*replay.worker, [&](const StationState& s) { return s.step == cli.events; }));
  EXPECT_EQ(replay.worker->latest()->snapshot->world_from_body.translation(), cli.final_pose.translation());
  EXPECT_EQ(replay.history.at(where->stamp)->snapshot, where->snapshot);
}

}  // namespace
}  // namespace tankside::core
