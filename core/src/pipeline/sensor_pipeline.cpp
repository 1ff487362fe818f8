#include "tankside/core/pipeline/sensor_pipeline.h"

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
    : perception_(options.perception), runner_(options.slam, initial_pose, options.known_ids) {
  if (options.dead_reckoning_beside) {
    SlamRunOptions dead_reckoning = options.slam;
    dead_reckoning.filter = "deadreckon";
    dead_reckoning_.emplace(dead_reckoning, initial_pose, options.known_ids);
  }
}

void SensorPipeline::process(const SensorEvent& event) {
  last_stamp_ = headerOf(event).capture;
  ++steps_;
  if (auto derived = perception_.process(event)) {
    runner_.process(*derived);
    if (dead_reckoning_) dead_reckoning_->process(*derived);
  }
}

SnapshotPtr SensorPipeline::snapshot() const {
  auto snapshot = std::make_shared<Snapshot>();
  snapshot->stamp = last_stamp_;
  snapshot->step = steps_;
  runner_.filter().fillSnapshot(*snapshot);
  snapshot->filter = runner_.filter().name();
  snapshot->scan = perception_.lastScan();
  if (!runner_.truth().empty()) snapshot->truth = runner_.truth().back().world_from_body;
  if (dead_reckoning_) {
    Snapshot dead_reckoning;
    dead_reckoning_->filter().fillSnapshot(dead_reckoning);
    snapshot->dead_reckoning = dead_reckoning.world_from_body;
    snapshot->dead_reckoning_covariance = dead_reckoning.pose_covariance;
  }
  PipelineDiagnostics& d = snapshot->diagnostics;
  d.laser_ms = perception_.lastLaserMs();
  d.valid_segments = perception_.lastLaserScan() ? static_cast<int>(perception_.lastLaserScan()->validCount()) : 0;
  const VoFrameResult& vo = perception_.visualOdometry().lastResult();
  d.vo_ms = vo.elapsed_ms;
  d.vo_score = vo.shift.score;
  d.vo_valid = vo.shift.valid;
  d.notes = perception_.notes();
  return snapshot;
}

}  // namespace tankside::core
