#pragma once
// The whole pipeline of architecture.md, one event at a time, the same for live, replay and
// headless: the perception stage (perception_stage.h: rangefinder, visual odometry) feeding
// the SLAM runner (compass, odometry, sightings, scan corners, EKF or FastSLAM), and a
// Snapshot of the result on request.

#include <cstdint>
#include <optional>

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
  // Also run dead reckoning (slam.* with filter deadreckon) on the same derived events, for
  // the station's comparison track and plots; the filter's numbers do not change.
  bool dead_reckoning_beside = false;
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

  // The current estimate with the last scan and its diagnostics.
  SnapshotPtr snapshot() const;

  const SlamRunner& runner() const { return runner_; }
  // The dead reckoning beside the filter; null unless options.dead_reckoning_beside.
  const SlamRunner* deadReckoning() const { return dead_reckoning_ ? &*dead_reckoning_ : nullptr; }
  const PerceptionStage& perception() const { return perception_; }

 private:
  PerceptionStage perception_;
  SlamRunner runner_;
  std::optional<SlamRunner> dead_reckoning_;
  Stamp last_stamp_;
  std::uint64_t steps_ = 0;
};

}  // namespace tankside::core
