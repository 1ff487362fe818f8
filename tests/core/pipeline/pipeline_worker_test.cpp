#include "tankside/core/pipeline/pipeline_worker.h"

#include <algorithm>
#include <thread>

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

TEST(PipelineWorker, PublishesFrameCoherentStatesFromTheSimulatedTrial) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  const Scenario scenario = test::bundledScenario("paper-room");
  SimOptions sim = SimOptions::clean();
  sim.duration_s = 3.0;
  SimulatedTrialSourceOptions pulled;
  pulled.real_time = false;
  SimulatedTrialSource source(scenario, sim, pulled);
  SensorPipelineOptions options = sensorPipelineOptionsFrom(registry);
  options.perception.forward_camera = sim.forward.camera();
  StateHistory history;
  PipelineWorkerOptions worker_options;
  worker_options.queue_capacity = 10000;
  PipelineWorker worker(source, options, scenario.start, worker_options, &registry, &history);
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

TEST(PipelineWorker, TheQueueOfStatesIsBoundedAndCountsWhatNoOneTook) {
  const Scenario scenario = test::bundledScenario("paper-room");
  SimOptions sim = SimOptions::clean();
  sim.duration_s = 1.0;
  SimulatedTrialSourceOptions pulled;
  pulled.real_time = false;
  SimulatedTrialSource source(scenario, sim, pulled);
  ParameterRegistry registry;
  defineCoreParameters(registry);
  PipelineWorkerOptions worker_options;
  worker_options.queue_capacity = 5;
  PipelineWorker worker(source, sensorPipelineOptionsFrom(registry), scenario.start, worker_options);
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
  ParameterRegistry registry;
  defineCoreParameters(registry);
  const Scenario scenario = test::bundledScenario("paper-room");
  SimOptions sim = SimOptions::clean();
  sim.duration_s = 60.0;
  SimulatedTrialSourceOptions pulled;
  pulled.real_time = false;
  SimulatedTrialSource source(scenario, sim, pulled);
  PipelineWorker worker(source, sensorPipelineOptionsFrom(registry), scenario.start, {}, &registry);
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

  // Headless, as tankside-cli slam runs it.
  MissionLogSourceOptions unpaced;
  unpaced.paced = false;
  auto headless_source = MissionLogSource::open(path, unpaced);
  const Pose2 start = headless_source->describe().initial_pose.value();
  PipelineWorkerOptions headless;
  headless.publish = false;
  PipelineWorker cli(*headless_source, options, start, headless);
  cli.runToEnd();
  const Pose2 final_pose = cli.pipeline().runner().filter().pose();
  const std::uint64_t events = cli.pipeline().steps();

  // The station's way: on a thread, into a history with a checkpoint every second.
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

struct HeadlessRun {
  Pose2 final_pose;
  std::uint64_t events = 0;
};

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

TEST(PipelineWorker, ARunToATimeHoldsThereAndCarriesOnToTheNumbersOfAnUninterruptedRun) {
  const std::string path = test::simulatedMissionLog("run-to", 6.0, 13);
  ParameterRegistry registry;
  defineCoreParameters(registry);
  const SensorPipelineOptions options = sensorPipelineOptionsFrom(registry);
  const Pose2 start = MissionLogSource::open(path)->describe().initial_pose.value();
  const HeadlessRun cli = headlessRun(path, options, start);

  HeldReplay replay(path, options, start);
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
  const std::string path = test::simulatedMissionLog("run-cancel", 6.0, 13);
  ParameterRegistry registry;
  defineCoreParameters(registry);
  const SensorPipelineOptions options = sensorPipelineOptionsFrom(registry);
  const Pose2 start = MissionLogSource::open(path)->describe().initial_pose.value();
  const HeadlessRun cli = headlessRun(path, options, start);

  HeldReplay replay(path, options, start);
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
