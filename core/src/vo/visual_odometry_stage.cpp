#include "tankside/core/vo/visual_odometry_stage.h"

#include <chrono>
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
      last_(other.last_),
      counts_(other.counts_) {}

VisualOdometryStage& VisualOdometryStage::operator=(const VisualOdometryStage& other) {
  if (this != &other) *this = VisualOdometryStage(other);
  return *this;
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
  // The motion since the reference is expected to be one frame's motion per frame elapsed.
  std::optional<Eigen::Vector2d> predicted;
  if (per_frame_px_) predicted = *per_frame_px_ * (reference_age_ + 1);
  last_.shift = estimateShift(reference_, current_, options_, predicted);
  last_.motion = bodyMotionFromShift(last_.shift, options_);

  std::optional<TranslationOdometry> odometry;
  if (last_.shift.valid) {
    odometry = TranslationOdometry{frame.header, last_.motion.delta_m, last_.motion.covariance_m2,
                                   last_.motion.rotation_rad, last_.motion.rotation_variance_rad2};
    per_frame_px_ = Eigen::Vector2d(last_.shift.du_px, last_.shift.dv_px) / (reference_age_ + 1);
    ++counts_.increments;
  } else {
    ++counts_.rejected;
  }
  const bool keep_reference = !last_.shift.valid && options_.method == VoMethod::kRefined &&
                              reference_age_ + 1 < options_.max_reference_age;
  if (keep_reference) {
    ++reference_age_;
  } else {
    if (!last_.shift.valid) {
      ++counts_.references_dropped;
      per_frame_px_.reset();
    }
    std::swap(reference_, current_);
    reference_header_ = frame.header;
    reference_age_ = 0;
  }
  finish();
  return odometry;
}

}  // namespace tankside::core
