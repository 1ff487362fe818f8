#pragma once
// A log run for review: one perception stage feeding one SLAM runner per filter (as `eval`
// does), recording what the review plots need besides the trajectories: the rangefinder's
// range per segment for each forward frame and the visual odometry's score for each
// downward frame, the true landmarks, and how many events of each kind the log held.
//
// Each runner sees exactly what `tankside-cli slam --filter F` feeds its one runner, so its
// trajectory and metrics are those of `slam` on the same log with the same options.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/model/sensor_event.h"
#include "tankside/core/pipeline/perception_stage.h"
#include "tankside/core/review/review_series.h"
#include "tankside/core/slam/slam_runner.h"

namespace tankside::core {

class ReviewRun {
 public:
  // One runner per entry of `filters`, all from `initial_pose`. Throws std::invalid_argument
  // for options that a part refuses.
  ReviewRun(const PerceptionOptions& perception, const std::vector<SlamRunOptions>& filters,
            const Pose2& initial_pose, bool known_ids);

  void process(const SensorEvent& event);

  // Tracks (in the order of `filters`), truth, laser ranges and VO scores.
  ReviewData data() const;

  const PerceptionStage& perception() const { return perception_; }
  const std::vector<SlamRunner>& runners() const { return runners_; }
  // Events read, by eventKindName.
  const std::map<std::string, std::uint64_t>& eventCounts() const { return event_counts_; }
  std::optional<Stamp> firstStamp() const { return first_stamp_; }
  std::optional<Stamp> lastStamp() const { return last_stamp_; }
  // The log's true landmarks (the last position given for each id), by id.
  const std::map<int, Eigen::Vector2d>& trueLandmarks() const { return true_landmarks_; }

 private:
  PerceptionStage perception_;
  std::vector<SlamRunner> runners_;
  std::vector<LaserRangeSample> laser_;
  std::vector<VoScoreSample> vo_;
  std::map<std::string, std::uint64_t> event_counts_;
  std::map<int, Eigen::Vector2d> true_landmarks_;
  std::optional<Stamp> first_stamp_;
  std::optional<Stamp> last_stamp_;
};

}  // namespace tankside::core
