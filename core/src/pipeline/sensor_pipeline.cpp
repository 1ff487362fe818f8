#include "tankside/core/pipeline/sensor_pipeline.h"

#include <chrono>
#include <string>

#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/sim/forward_camera_renderer.h"
#include "tankside/core/vo/vo_parameters.h"

namespace tankside::core {

SensorPipelineOptions sensorPipelineOptionsFrom(const ParameterRegistry& registry) {
  SensorPipelineOptions options;
  options.slam = slamRunOptionsFrom(registry);
  options.perception.laser = laserOptionsFrom(registry);
  options.perception.vo = voOptionsFrom(registry);
  options.perception.forward_camera = ForwardCameraOptions().camera();
  return options;
}

SensorPipeline::SensorPipeline(const SensorPipelineOptions& options, const Pose2& initial_pose)
    : perception_(options.perception) {
  runners_.reserve(1 + options.more_filters.size());
  runners_.emplace_back(options.slam, initial_pose, options.known_ids);
  for (const SlamRunOptions& more : options.more_filters) runners_.emplace_back(more, initial_pose, options.known_ids);
}

void SensorPipeline::process(const SensorEvent& event) {
  last_stamp_ = headerOf(event).capture;
  ++steps_;
  if (auto derived = perception_.process(event)) {
    const auto start = std::chrono::steady_clock::now();
    for (SlamRunner& runner : runners_) runner.process(*derived);
    last_slam_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
}

SnapshotPtr SensorPipeline::snapshot() const {
  auto snapshot = std::make_shared<Snapshot>();
  snapshot->stamp = last_stamp_;
  snapshot->step = steps_;
  const SlamRunner& runner = runners_.front();
  runner.filter().fillSnapshot(*snapshot);
  snapshot->filter = runner.filter().name();
  snapshot->scan = perception_.lastScan();
  snapshot->lines = runner.lastLines();
  snapshot->corners = runner.lastCorners();
  snapshot->links = runner.lastLinks();
  if (!runner.truth().empty()) snapshot->truth = runner.truth().back().world_from_body;
  for (std::size_t i = 1; i < runners_.size(); ++i) {
    if (std::string(runners_[i].filter().name()) != "deadreckon") continue;
    Snapshot dead_reckoning;
    runners_[i].filter().fillSnapshot(dead_reckoning);
    snapshot->dead_reckoning = dead_reckoning.world_from_body;
    snapshot->dead_reckoning_covariance = dead_reckoning.pose_covariance;
    break;
  }
  PipelineDiagnostics& d = snapshot->diagnostics;
  d.laser_ms = perception_.lastLaserMs();
  d.slam_ms = last_slam_ms_;
  d.dropped_frames = dropped_frames_;
  d.valid_segments = perception_.lastLaserScan() ? static_cast<int>(perception_.lastLaserScan()->validCount()) : 0;
  const VoFrameResult& vo = perception_.visualOdometry().lastResult();
  d.vo_ms = vo.elapsed_ms;
  d.vo_score = vo.shift.score;
  d.vo_valid = vo.shift.valid;
  d.notes = perception_.notes();
  return snapshot;
}

}  // namespace tankside::core
