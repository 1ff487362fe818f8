#include "tankside/core/pipeline/pipeline_worker.h"

#include <gtest/gtest.h>

#include "../sim/sim_test_scenarios.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/sim/simulated_trial.h"

namespace tankside::core {
namespace {

TEST(PipelineWorker, ProcessesEveryEventOnItsThreadAndPublishes) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  const Scenario scenario = test::bundledScenario("paper-room");
  SimOptions sim = SimOptions::clean();
  sim.duration_s = 4.0;
  SimulatedTrial trial(scenario, sim);
  PipelineWorker worker(registry, sim.forward.camera(), scenario.start);
  worker.start();
  EXPECT_FALSE(worker.latest().snapshot);
  std::vector<SensorEvent> events;
  while (auto e = trial.next()) events.push_back(e->event);
  for (const auto& e : events) {
    worker.submit(e);
    // Frames are latest-only: submitting them faster than they are processed drops some.
  }
  worker.waitUntilIdle();
  const PipelineOutput out = worker.latest();
  ASSERT_TRUE(out.snapshot);
  EXPECT_TRUE(out.error.empty()) << out.error;
  ASSERT_TRUE(out.laser);
  EXPECT_EQ(out.laser->segments.size(), 23u);
  EXPECT_EQ(out.snapshot->filter, "ekf");
  ASSERT_TRUE(out.snapshot->truth.has_value());
  // Dropped frames lose visual odometry, so the estimate is only roughly where the vehicle is.
  EXPECT_LT((out.snapshot->world_from_body.translation() - out.snapshot->truth->translation()).norm(), 0.3);

  // A restart starts afresh; a refused laser setting leaves the old one and says so.
  worker.restart(scenario.start);
  registry.set("laser.min_depth_m", 9.0);  // above max_depth_m (8 m): refused as a pair
  worker.submit(events.front());
  for (const auto& e : events) {
    if (std::holds_alternative<ForwardFrame>(e)) {
      worker.submit(e);
      break;
    }
  }
  worker.waitUntilIdle();
  const PipelineOutput after = worker.latest();
  EXPECT_EQ(after.restarts, 1u);
  EXPECT_NE(after.refused_settings.find("min_depth_m"), std::string::npos) << after.refused_settings << " / " << after.error;
  worker.stop();
}

}  // namespace
}  // namespace tankside::core
