#include "tankside/core/pipeline/perception_stage.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace tankside::core {

PerceptionStage::PerceptionStage(const PerceptionOptions& options)
    : options_(options), rangefinder_(options.forward_camera, options.laser), vo_(options.vo) {}

void PerceptionStage::setOptions(const PerceptionOptions& options) {
  LaserRangefinder rangefinder(options.forward_camera, options.laser);  // throws before anything changes
  options.vo.check();
  rangefinder_ = std::move(rangefinder);
  vo_.setOptions(options.vo);
  options_ = options;
}

void PerceptionStage::note(const std::string& kind, const std::string& text) {
  if (std::find(noted_kinds_.begin(), noted_kinds_.end(), kind) != noted_kinds_.end()) return;
  noted_kinds_.push_back(kind);
  notes_.push_back(text);
}

std::optional<SensorEvent> PerceptionStage::process(const SensorEvent& event) {
  if (const auto* frame = std::get_if<ForwardFrame>(&event)) {
    ++counts_.forward_frames;
    const auto start = std::chrono::steady_clock::now();
    try {
      last_laser_ = rangefinder_.measure(frame->image_bgr);
    } catch (const std::invalid_argument& e) {
      ++counts_.forward_frames_refused;
      note("forward", std::string("forward frames refused by the rangefinder: ") + e.what());
      return std::nullopt;
    }
    last_laser_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    counts_.valid_segments += last_laser_->validCount();
    RangeScanEvent scan{frame->header, last_laser_->toRangeScan(options_.laser.mounting, options_.laser.max_depth_m)};
    last_scan_ = scan.scan;
    return SensorEvent(std::move(scan));
  }
  if (const auto* frame = std::get_if<DownwardFrame>(&event)) {
    ++counts_.downward_frames;
    try {
      if (auto odometry = vo_.process(*frame)) return SensorEvent(std::move(*odometry));
    } catch (const std::invalid_argument& e) {
      ++counts_.downward_frames_refused;
      note("downward", std::string("downward frames refused by the visual odometry: ") + e.what());
    }
    return std::nullopt;
  }
  if (std::holds_alternative<RangeScanEvent>(event) && counts_.forward_frames > 0) {
    ++counts_.recorded_scans_passed_over;
    note("recorded scans", "recorded range scans passed over: the scans come from the forward frames");
    return std::nullopt;
  }
  if (std::holds_alternative<TranslationOdometry>(event) && counts_.downward_frames > 0) {
    ++counts_.recorded_vo_passed_over;
    note("recorded vo", "recorded visual odometry passed over: it comes from the downward frames");
    return std::nullopt;
  }
  return event;
}

}  // namespace tankside::core
