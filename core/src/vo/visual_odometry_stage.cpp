#include "tankside/core/vo/visual_odometry_stage.h"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace tankside::core {

VisualOdometryStage::VisualOdometryStage(const VoOptions& options)
    : options_(options), preparer_(options) {
  options_.check();
}

void VisualOdometryStage::setOptions(const VoOptions& options) {
  options.check();
  if (options.method != options_.method || options.resample_factor != options_.resample_factor)
    restart_ = true;
  options_ = options;
  preparer_ = FramePreparer(options);
}

void VisualOdometryStage::reset() {
  restart_ = true;
  has_reference_ = false;
  per_frame_px_.reset();
  last_ = {};
  counts_ = {};
}

VisualOdometryStage::VisualOdometryStage(const VisualOdometryStage& other)
    : options_(other.options_),
      preparer_(other.preparer_),
      restart_(other.restart_),
      has_reference_(other.has_reference_),
      reference_(clonePreparedFrame(other.reference_)),
      current_(clonePreparedFrame(other.current_)),
      reference_header_(other.reference_header_),
      reference_age_(other.reference_age_),
      per_frame_px_(other.per_frame_px_),
      motion_measured_at_s_(other.motion_measured_at_s_),
      last_(other.last_),
      counts_(other.counts_) {}

VisualOdometryStage& VisualOdometryStage::operator=(const VisualOdometryStage& other) {
  if (this != &other) *this = VisualOdometryStage(other);
  return *this;
}

double VisualOdometryStage::framesSinceReference(const EventHeader& current) const {
  // Sequence numbers count the frames lost upstream too; where they do not increase (a log
  // without them) or jump implausibly, the frames this stage has seen are counted.
  const double seen = reference_age_ + 1;
  if (current.sequence > reference_header_.sequence) {
    const std::uint64_t counted = current.sequence - reference_header_.sequence;
    if (counted >= static_cast<std::uint64_t>(seen) && counted <= static_cast<std::uint64_t>(seen) + kMaxLostFrames) {
      return static_cast<double>(counted);
    }
  }
  return seen;
}

std::optional<ShiftPrior> VisualOdometryStage::reachableShift(const EventHeader& current,
                                                              const std::optional<Eigen::Vector2d>& predicted) const {
  if (options_.method != VoMethod::kRefined) return std::nullopt;
  // In double: stamps of a hostile log may be far apart enough to overflow their difference.
  const double elapsed_s = current.capture.seconds() - reference_header_.capture.seconds();
  // Stamps that do not tell the time between the frames bound nothing.
  if (!(elapsed_s > 0.0) || !std::isfinite(elapsed_s)) return std::nullopt;
  // While the motion is unknown: from no motion, as far as the top speed goes in that time.
  const double speed_reach_m = options_.max_speed_mps > 0.0 ? options_.max_speed_mps * elapsed_s
                                                            : std::numeric_limits<double>::infinity();
  // Once it is known: from the predicted shift, as far as the vehicle's velocity can have
  // changed since it was measured (the greatest acceleration times the age of the
  // measurement, from the middle of the interval it was measured over) carries it in that
  // time; unless that reaches farther than the top speed does.
  if (predicted && options_.max_acceleration_mps2 > 0.0) {
    const double age_s = std::max(elapsed_s, current.capture.seconds() - motion_measured_at_s_);
    const double acceleration_reach_m = options_.max_acceleration_mps2 * age_s * elapsed_s;
    if (acceleration_reach_m < speed_reach_m) {
      return ShiftPrior{*predicted, acceleration_reach_m / options_.scale_m_per_px + options_.prediction_gate_px};
    }
  }
  if (!std::isfinite(speed_reach_m)) return std::nullopt;
  return ShiftPrior{Eigen::Vector2d::Zero(), speed_reach_m / options_.scale_m_per_px + options_.prediction_gate_px};
}

std::optional<TranslationOdometry> VisualOdometryStage::process(const DownwardFrame& frame) {
  const auto started = std::chrono::steady_clock::now();
  ++counts_.frames;
  preparer_.prepare(frame.image, current_);
  last_ = {};
  last_.header = frame.header;
  const auto finish = [&] {
    last_.elapsed_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
  };
  if (restart_ || !has_reference_ || reference_.size != current_.size) {
    restart_ = false;
    has_reference_ = true;
    std::swap(reference_, current_);
    reference_header_ = frame.header;
    reference_age_ = 0;
    per_frame_px_.reset();
    ++counts_.restarts;
    finish();
    return std::nullopt;
  }

  last_.has_reference = true;
  last_.reference_sequence = reference_header_.sequence;
  // The motion since the reference is expected to be one frame's motion per frame elapsed
  // (frames lost upstream included).
  const double frames_elapsed = framesSinceReference(frame.header);
  std::optional<Eigen::Vector2d> predicted;
  if (per_frame_px_) predicted = *per_frame_px_ * frames_elapsed;
  const std::optional<ShiftPrior> reachable = reachableShift(frame.header, predicted);
  // A prediction too old to bound the shift better than the top speed does neither places the
  // template nor lowers the correlation needed.
  if (reachable && predicted && reachable->shift_px.isZero() && !predicted->isZero()) predicted.reset();
  last_.shift = estimateShift(reference_, current_, options_, predicted, reachable);
  last_.motion = bodyMotionFromShift(last_.shift, options_);

  std::optional<TranslationOdometry> odometry;
  if (last_.shift.valid) {
    odometry = TranslationOdometry{frame.header, last_.motion.delta_m, last_.motion.covariance_m2,
                                   last_.motion.rotation_rad, last_.motion.rotation_variance_rad2};
    per_frame_px_ = Eigen::Vector2d(last_.shift.du_px, last_.shift.dv_px) / frames_elapsed;
    motion_measured_at_s_ = 0.5 * (reference_header_.capture.seconds() + frame.header.capture.seconds());
    ++counts_.increments;
  } else {
    ++counts_.rejected;
  }
  const bool keep_reference = !last_.shift.valid && options_.method == VoMethod::kRefined &&
                              reference_age_ + 1 < options_.max_reference_age;
  if (keep_reference) {
    ++reference_age_;
  } else {
    // The last motion measured stays the prediction, its bound widening with its age.
    if (!last_.shift.valid) ++counts_.references_dropped;
    std::swap(reference_, current_);
    reference_header_ = frame.header;
    reference_age_ = 0;
  }
  finish();
  return odometry;
}

}  // namespace tankside::core
