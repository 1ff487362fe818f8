#pragma once
// The whole pipeline of architecture.md, one event at a time, the same for live, replay and
// headless: the perception stage (perception_stage.h: rangefinder, visual odometry) feeding
// the SLAM runner (compass, odometry, sightings, scan corners, EKF or FastSLAM), and a
// Snapshot of the result on request. A copy is an independent checkpoint: continuing it with
// the same events gives the same numbers, bit for bit, as continuing the original.

#include <cstdint>
#include <vector>

#include "tankside/core/model/sensor_event.h"
#include "tankside/core/model/snapshot.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/perception_stage.h"
#include "tankside/core/slam/slam_parameters.h"
#include "tankside/core/slam/slam_runner.h"

namespace tankside::core {

struct SensorPipelineOptions {
  PerceptionOptions perception;
  SlamRunOptions slam;
  bool known_ids = false;  // sightings' ids are the correspondences
  // More filters fed by the same perception (eval: EKF, FastSLAM and dead reckoning on one
  // trial); runner(1), runner(2), ... in this order.
  std::vector<SlamRunOptions> more_filters;
};

// Every part from the registry (`slam.*`, `laser.*`, `vo.*`, ...); the forward camera is the
// simulated vehicle's until a calibration says otherwise. Throws like each part's own *From().
SensorPipelineOptions sensorPipelineOptionsFrom(const ParameterRegistry& registry);

class SensorPipeline {
 public:
  // Throws std::invalid_argument for options that a part refuses.
  SensorPipeline(const SensorPipelineOptions& options, const Pose2& initial_pose);

  void process(const SensorEvent& event);
  // See PerceptionStage::setOptions; the filter keeps its state.
  void setPerceptionOptions(const PerceptionOptions& options) { perception_.setOptions(options); }

  // What the source dropped so far, for the snapshot's diagnostics.
  void setDroppedFrames(std::uint64_t dropped) { dropped_frames_ = dropped; }

  // The current estimate of the first filter with the last scan, its lines and corners, the
  // step's association links and its diagnostics (timings of the last frame and event); with
  // a "deadreckon" runner among more_filters, its pose as Snapshot::dead_reckoning.
  SnapshotPtr snapshot() const;

  const SlamRunner& runner(std::size_t filter = 0) const { return runners_.at(filter); }
  std::size_t filterCount() const { return runners_.size(); }
  const PerceptionStage& perception() const { return perception_; }
  Stamp lastStamp() const { return last_stamp_; }
  std::uint64_t steps() const { return steps_; }

 private:
  PerceptionStage perception_;
  std::vector<SlamRunner> runners_;
  Stamp last_stamp_;
  std::uint64_t steps_ = 0;
  double last_slam_ms_ = 0.0;
  std::uint64_t dropped_frames_ = 0;
};

}  // namespace tankside::core
