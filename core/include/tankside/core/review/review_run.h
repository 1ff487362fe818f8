#pragma once
// What a review needs of a headless run besides the trajectories, gathered while the one
// wiring (PipelineWorker::runToEnd, pipeline_worker.h) runs a log: pass observe() as its
// EventObserver. It records the rangefinder's range per segment for each forward frame it
// did not refuse, the visual odometry's score for each downward frame matched against a
// reference, the true landmarks, and how many events of each kind the log held. data() then
// takes each filter's trajectory (runner 0, 1, ...) and the truth from the pipeline itself,
// so a filter's track and metrics are those of `tankside-cli slam --filter F` on that log.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/model/sensor_event.h"
#include "tankside/core/pipeline/sensor_pipeline.h"
#include "tankside/core/review/review_series.h"

namespace tankside::core {

class ReviewRun {
 public:
  // After `pipeline` processed `event`.
  void observe(const SensorEvent& event, const SensorPipeline& pipeline);

  // Tracks (in the pipeline's runner order), truth, laser ranges and VO scores.
  ReviewData data(const SensorPipeline& pipeline) const;

  // Events read, by eventKindName.
  const std::map<std::string, std::uint64_t>& eventCounts() const { return event_counts_; }
  std::optional<Stamp> firstStamp() const { return first_stamp_; }
  std::optional<Stamp> lastStamp() const { return last_stamp_; }
  // The log's true landmarks (the last position given for each id), by id.
  const std::map<int, Eigen::Vector2d>& trueLandmarks() const { return true_landmarks_; }

 private:
  std::vector<LaserRangeSample> laser_;
  std::vector<VoScoreSample> vo_;
  std::map<std::string, std::uint64_t> event_counts_;
  std::map<int, Eigen::Vector2d> true_landmarks_;
  std::optional<Stamp> first_stamp_;
  std::optional<Stamp> last_stamp_;
  PerceptionCounts seen_{};
  std::uint64_t vo_frames_seen_ = 0;
};

}  // namespace tankside::core
