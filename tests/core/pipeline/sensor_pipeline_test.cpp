#include "tankside/core/pipeline/sensor_pipeline.h"

#include <gtest/gtest.h>

#include "../sim/sim_test_scenarios.h"
#include "tankside/core/eval/trajectory_metrics.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/downward_camera_renderer.h"
#include "tankside/core/sim/floor_texture.h"
#include "tankside/core/sim/simulated_trial.h"

namespace tankside::core {
namespace {

SensorPipelineOptions defaults(const std::string& filter) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  registry.setFromText("slam.filter", filter);
  return sensorPipelineOptionsFrom(registry);
}

// The first seconds of the paper-room trial through the whole pipeline: images in, pose out.
TEST(SensorPipeline, RunsTheSimulatedTrialFromItsImages) {
  const Scenario scenario = test::bundledScenario("paper-room");
  SimOptions sim = SimOptions::clean();
  sim.seed = 5;
  sim.duration_s = 25.0;
  SimulatedTrial trial(scenario, sim);
  SensorPipeline pipeline(defaults("ekf"), scenario.start);
  std::size_t forward = 0;
  while (auto event = trial.next()) {
    forward += std::holds_alternative<ForwardFrame>(event->event) ? 1 : 0;
    pipeline.process(event->event);
  }
  const PerceptionCounts& counts = pipeline.perception().counts();
  EXPECT_EQ(counts.forward_frames, forward);
  EXPECT_EQ(counts.forward_frames_refused, 0u);
  EXPECT_GT(static_cast<double>(counts.valid_segments) / static_cast<double>(forward), 20.0);
  EXPECT_GT(pipeline.perception().visualOdometry().counts().increments, forward - 5);
  EXPECT_GT(pipeline.runner().counts().corners, 30u);  // corners of the scans used, 5 a second

  const TrajectoryMetrics metrics = evaluateTrajectory(pipeline.runner().trajectory(), pipeline.runner().truth());
  ASSERT_TRUE(metrics.max_error_m.has_value());
  EXPECT_LT(*metrics.max_error_m, 0.05);
  ASSERT_TRUE(metrics.nees_mean.has_value());
  EXPECT_LT(*metrics.nees_mean, 9.35);  // inside the 95 % band of a 3-DOF NEES

  const SnapshotPtr snapshot = pipeline.snapshot();
  EXPECT_EQ(snapshot->filter, "ekf");
  EXPECT_GE(snapshot->landmarks.size(), 1u);  // the first corner; the others come later in the loop
  EXPECT_EQ(snapshot->scan.readings.size(), 23u);
  EXPECT_TRUE(snapshot->truth.has_value());
  EXPECT_LT((snapshot->world_from_body.translation() - snapshot->truth->translation()).norm(), 0.05);
  EXPECT_GT(snapshot->diagnostics.valid_segments, 15);
}

TEST(PerceptionStage, TheVisualOdometrysTurnReachesTheOdometryEvent) {
  PerceptionOptions options = defaults("ekf").perception;
  PerceptionStage perception(options);
  const FloorTexture floor(FloorTextureOptions::clean(), {0.0, 0.0}, {2.0, 2.0}, 3);
  DownwardCameraRenderer camera(DownwardCameraOptions::clean(), floor, 4);
  const Pose2 a(1.0, 1.0, -0.4);
  const Pose2 b = a * Pose2(0.004, 0.001, 0.015);
  EXPECT_FALSE(perception.process(SensorEvent(DownwardFrame{{}, camera.render(a)})).has_value());
  const auto event = perception.process(SensorEvent(DownwardFrame{{}, camera.render(b)}));
  ASSERT_TRUE(event.has_value());
  const auto* odometry = std::get_if<TranslationOdometry>(&*event);
  ASSERT_NE(odometry, nullptr);
  ASSERT_TRUE(odometry->rotation_rad.has_value());
  EXPECT_NEAR(*odometry->rotation_rad, 0.015, 3e-4);
  EXPECT_GT(odometry->rotation_variance_rad2, 0.0);

  // The paper's method measures no turn, and its events say so.
  options.vo.method = VoMethod::kPaper;
  PerceptionStage paper(options);
  paper.process(SensorEvent(DownwardFrame{{}, camera.render(a)}));
  const auto translation = paper.process(SensorEvent(DownwardFrame{{}, camera.render(b)}));
  ASSERT_TRUE(translation.has_value());
  EXPECT_FALSE(std::get<TranslationOdometry>(*translation).rotation_rad.has_value());
}

TEST(SensorPipeline, RecordedScansAreNotCountedTwice) {
  SensorPipeline pipeline(defaults("ekf"), Pose2());
  RangeScanEvent recorded;
  recorded.scan = RangeScan::fromEvenBeams(-0.5, 0.05, 8.0, std::vector<double>(21, 2.0));
  pipeline.process(SensorEvent(recorded));
  EXPECT_EQ(pipeline.runner().counts().scans, 1u);  // no images yet: the recorded scan is used
  pipeline.process(SensorEvent(ForwardFrame{{}, cv::Mat::zeros(480, 640, CV_8UC3)}));
  EXPECT_EQ(pipeline.runner().counts().scans, 2u);
  pipeline.process(SensorEvent(recorded));
  EXPECT_EQ(pipeline.runner().counts().scans, 2u);
  EXPECT_EQ(pipeline.perception().counts().recorded_scans_passed_over, 1u);
}

TEST(SensorPipeline, BadFramesAreCountedAndNotedNotThrown) {
  SensorPipeline pipeline(defaults("ekf"), Pose2());
  pipeline.process(SensorEvent(ForwardFrame{{}, cv::Mat::zeros(240, 320, CV_8UC3)}));
  pipeline.process(SensorEvent(ForwardFrame{{}, cv::Mat()}));
  pipeline.process(SensorEvent(DownwardFrame{{}, cv::Mat()}));
  const PerceptionCounts& counts = pipeline.perception().counts();
  EXPECT_EQ(counts.forward_frames_refused, 2u);
  EXPECT_EQ(counts.downward_frames_refused, 1u);
  ASSERT_EQ(pipeline.perception().notes().size(), 2u);  // one note per kind
  EXPECT_NE(pipeline.perception().notes()[0].find("320x240"), std::string::npos) << pipeline.perception().notes()[0];
}

}  // namespace
}  // namespace tankside::core
