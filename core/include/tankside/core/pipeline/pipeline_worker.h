#pragma once
// The pipeline on its own worker thread, as the station runs it live (architecture.md,
// "Threads"): events are submitted from the receiving thread, processed in order, and after
// each forward frame (and at least every 50 ms of work) an immutable output is published
// that the GUI picks up whenever it draws.
//
// Camera frames are latest-only: a frame still waiting when a newer one of the same camera
// arrives is dropped and counted. Every other event is kept, in order. `laser.*` and `vo.*`
// changes in the registry take effect at the next frame; other changes at the next restart.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/laser/laser_scan.h"
#include "tankside/core/model/snapshot.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/sensor_pipeline.h"

namespace tankside::core {

struct PipelineOutput {
  SnapshotPtr snapshot;                       // null before the first publication
  std::shared_ptr<const LaserScan> laser;     // the last forward frame's segments
  std::shared_ptr<const VoFrameResult> vo;    // the last downward frame's match
  std::uint64_t dropped_frames = 0;           // frames replaced while waiting
  std::uint64_t restarts = 0;
  std::string error;                          // why the worker stopped, if it did
  std::string refused_settings;               // the last laser/vo change that was refused
};

class PipelineWorker {
 public:
  // `registry` must outlive the worker. Throws like sensorPipelineOptionsFrom().
  PipelineWorker(const ParameterRegistry& registry, const CameraModel& forward_camera, const Pose2& start);
  ~PipelineWorker();  // stops and joins
  PipelineWorker(const PipelineWorker&) = delete;
  PipelineWorker& operator=(const PipelineWorker&) = delete;

  void start();
  void stop();

  // Any thread.
  void submit(const SensorEvent& event);
  // Starts afresh from `start` with the registry's current values, after the events already
  // submitted (a new trial, a new log).
  void restart(const Pose2& start);

  PipelineOutput latest() const;
  // Blocks until every event submitted so far has been processed (tests, replay).
  void waitUntilIdle();

 private:
  struct Item {
    bool restart = false;
    Pose2 start;
    SensorEvent event;
  };
  void run();
  void publish(const SensorPipeline& pipeline);
  SensorPipelineOptions optionsNow() const;

  const ParameterRegistry& registry_;
  CameraModel forward_camera_;
  Pose2 start_;
  std::thread thread_;
  bool stop_ = false;                  // guarded by mutex_
  bool busy_ = false;                  // guarded by mutex_
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::deque<Item> queue_;             // guarded by mutex_
  PipelineOutput output_;              // guarded by mutex_
  std::uint64_t dropped_frames_ = 0;   // guarded by mutex_
};

}  // namespace tankside::core
