#pragma once
// The perception half of the pipeline: forward frames through the rangefinder become range
// scans (body frame), downward frames through the visual odometry become translations;
// every other event passes unchanged. What comes out is what the SLAM runner takes, so one
// perception stage can feed several filters.
//
// A source that carries both the images and what a vehicle derived from them (a range scan
// or visual-odometry record) must not be counted twice: once the stage has seen a forward
// (downward) frame it derives the scans (translations) itself and passes over recorded ones,
// counting them. Bad frames (wrong size, unreadable) are counted and noted, never thrown.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/laser/laser_options.h"
#include "tankside/core/laser/laser_rangefinder.h"
#include "tankside/core/model/sensor_event.h"
#include "tankside/core/vo/visual_odometry_stage.h"
#include "tankside/core/vo/vo_options.h"

namespace tankside::core {

struct PerceptionOptions {
  LaserRangefinderOptions laser;
  VoOptions vo;
  CameraModel forward_camera;  // the calibration the rangefinder undistorts with
};

struct PerceptionCounts {
  std::uint64_t forward_frames = 0;
  std::uint64_t forward_frames_refused = 0;
  std::uint64_t valid_segments = 0;           // summed over frames
  std::uint64_t downward_frames = 0;
  std::uint64_t downward_frames_refused = 0;
  std::uint64_t recorded_scans_passed_over = 0;
  std::uint64_t recorded_vo_passed_over = 0;
};

class PerceptionStage {
 public:
  // Throws std::invalid_argument for options that a part refuses.
  explicit PerceptionStage(const PerceptionOptions& options);

  // New settings from the next frame on. The visual odometry keeps its reference unless its
  // method or resampling changed (see VisualOdometryStage::setOptions). Throws
  // std::invalid_argument for refused options, keeping the current ones.
  void setOptions(const PerceptionOptions& options);

  // The event for the SLAM runner, or nullopt when there is none (a first downward frame,
  // a refused frame, a recorded scan passed over).
  std::optional<SensorEvent> process(const SensorEvent& event);

  const PerceptionCounts& counts() const { return counts_; }
  const VisualOdometryStage& visualOdometry() const { return vo_; }
  // The rangefinder's last result and its time, for overlays; empty before the first frame.
  const std::optional<LaserScan>& lastLaserScan() const { return last_laser_; }
  double lastLaserMs() const { return last_laser_ms_; }
  const RangeScan& lastScan() const { return last_scan_; }
  // Remarks on what was refused or passed over, each kind once with its first cause.
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  void note(const std::string& kind, const std::string& text);

  PerceptionOptions options_;
  LaserRangefinder rangefinder_;
  VisualOdometryStage vo_;
  PerceptionCounts counts_;
  std::optional<LaserScan> last_laser_;
  double last_laser_ms_ = 0.0;
  RangeScan last_scan_;
  std::vector<std::string> notes_;
  std::vector<std::string> noted_kinds_;
};

}  // namespace tankside::core
