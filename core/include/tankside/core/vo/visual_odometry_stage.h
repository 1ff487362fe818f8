#pragma once
// The visual odometry as a pipeline stage: downward frames in, body-frame translations out.
//
//   VisualOdometryStage vo(options);
//   for each DownwardFrame f:
//     if (auto odometry = vo.process(f)) filter.feed(*odometry);   // TranslationOdometry
//     vo.lastResult();                                             // du, dv, score, reason
//
// The first frame only becomes the reference. Each later frame is matched against the
// reference; a valid match yields a TranslationOdometry (delta_m: body-frame motion since the
// reference, covariance_m2 for the SLAM core, the turn with its variance when the method
// measures one (refined), header of the current frame) and the frame
// becomes the next reference. A failed match yields nothing: the refined method keeps its
// reference for up to max_reference_age frames, so the next good frame still carries the
// whole motion; after that (and always in the paper method) the current frame replaces it
// and that stretch of motion is lost, which lastResult() and counts() report.
//
// A match must also be one the vehicle can make (VoOptions::max_speed_mps and
// max_acceleration_mps2): while the motion is unknown, a shift no farther from no motion than
// the top speed reaches in the time between the frames' capture stamps; once it is known, one
// no farther from the predicted shift than a velocity changed by the greatest acceleration
// since it was measured carries the vehicle in that time (where that is less than the top
// speed's reach). The last motion measured stays the prediction when a reference is dropped. On a tiled floor the other periods of the pattern are
// then no rivals, also when frames are lost; and one wrong period cannot be taken first and
// then followed, because the first bound comes from the vehicle's top speed, not from a match.
// Stamps that do not increase bound nothing.
//
// Frames must be 8-bit grey or BGR and all of one size; a frame of another size restarts
// the stage from it (the camera was changed). Not thread-safe: one stage per pipeline.

#include <cstdint>
#include <optional>
#include <string>

#include "tankside/core/model/sensor_event.h"
#include "tankside/core/vo/body_motion.h"
#include "tankside/core/vo/prepared_frame.h"
#include "tankside/core/vo/shift_estimator.h"
#include "tankside/core/vo/vo_options.h"

namespace tankside::core {

struct VoFrameResult {
  EventHeader header{};        // of the frame processed
  bool has_reference = false;  // false for a first frame, which only becomes the reference
  std::uint64_t reference_sequence = 0;
  ShiftEstimate shift{};    // since the reference; valid, reason
  BodyMotion motion{};      // eq. 14 of `shift`
  double elapsed_ms = 0.0;  // preparing and matching this frame
};

struct VoCounts {
  std::uint64_t frames = 0;
  std::uint64_t increments = 0;          // TranslationOdometry produced
  std::uint64_t rejected = 0;            // frames whose match was not valid
  std::uint64_t references_dropped = 0;  // times motion was lost by restarting the reference
  std::uint64_t restarts = 0;  // frames that started the stage afresh (first, size change)
};

class VisualOdometryStage {
 public:
  // Throws std::invalid_argument for options that fail check().
  explicit VisualOdometryStage(const VoOptions& options);
  // A copy owns its own pixels (cv::Mat copies would share them): continuing the copy gives
  // the numbers continuing the original would.
  VisualOdometryStage(const VisualOdometryStage& other);
  VisualOdometryStage& operator=(const VisualOdometryStage& other);
  VisualOdometryStage(VisualOdometryStage&&) = default;
  VisualOdometryStage& operator=(VisualOdometryStage&&) = default;

  // New options take effect at the next frame; a change of method or resampling restarts
  // from that frame.
  void setOptions(const VoOptions& options);
  const VoOptions& options() const { return options_; }

  // Throws std::invalid_argument for an image that is empty or not 8-bit grey/BGR/BGRA.
  std::optional<TranslationOdometry> process(const DownwardFrame& frame);

  const VoFrameResult& lastResult() const { return last_; }
  const VoCounts& counts() const { return counts_; }
  void reset();

 private:
  // A sequence gap larger than this beyond the frames seen is not taken as frames lost.
  static constexpr std::uint64_t kMaxLostFrames = 100;
  double framesSinceReference(const EventHeader& current) const;
  std::optional<ShiftPrior> reachableShift(const EventHeader& current,
                                           const std::optional<Eigen::Vector2d>& predicted) const;

  VoOptions options_;
  FramePreparer preparer_;
  bool restart_ = true;
  bool has_reference_ = false;
  PreparedFrame reference_;
  PreparedFrame current_;  // swapped with reference_ when it becomes the reference
  EventHeader reference_header_{};
  int reference_age_ = 0;
  // The last valid per-frame shift, for placing the next template and judging its match;
  // unknown at the start. Measured over the interval whose middle is motion_measured_at_s_
  // (capture time).
  std::optional<Eigen::Vector2d> per_frame_px_;
  double motion_measured_at_s_ = 0.0;
  VoFrameResult last_{};
  VoCounts counts_{};
};

}  // namespace tankside::core
