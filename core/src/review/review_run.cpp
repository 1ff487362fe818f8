#include "tankside/core/review/review_run.h"

#include <limits>

namespace tankside::core {

ReviewRun::ReviewRun(const PerceptionOptions& perception, const std::vector<SlamRunOptions>& filters,
                     const Pose2& initial_pose, bool known_ids)
    : perception_(perception) {
  runners_.reserve(filters.size());
  for (const SlamRunOptions& f : filters) runners_.emplace_back(f, initial_pose, known_ids);
}

void ReviewRun::process(const SensorEvent& event) {
  const Stamp capture = headerOf(event).capture;
  if (!first_stamp_) first_stamp_ = capture;
  last_stamp_ = capture;
  ++event_counts_[eventKindName(event)];
  if (const auto* landmark = std::get_if<GroundTruthLandmark>(&event)) {
    true_landmarks_[landmark->id] = landmark->position_m;
  }

  const PerceptionCounts before = perception_.counts();
  const std::uint64_t vo_frames_before = perception_.visualOdometry().counts().frames;
  const std::optional<SensorEvent> derived = perception_.process(event);
  const PerceptionCounts& after = perception_.counts();
  if (after.forward_frames > before.forward_frames &&
      after.forward_frames_refused == before.forward_frames_refused && perception_.lastLaserScan()) {
    LaserRangeSample sample;
    sample.t_s = capture.seconds();
    for (const LaserSegment& s : perception_.lastLaserScan()->segments) {
      sample.range_m.push_back(s.valid() ? s.range_m : std::numeric_limits<double>::quiet_NaN());
    }
    laser_.push_back(std::move(sample));
  }
  const VoFrameResult& vo = perception_.visualOdometry().lastResult();
  if (perception_.visualOdometry().counts().frames > vo_frames_before && vo.has_reference) {
    vo_.push_back({capture.seconds(), vo.shift.score, vo.shift.valid});
  }
  if (derived) {
    for (SlamRunner& runner : runners_) runner.process(*derived);
  }
}

ReviewData ReviewRun::data() const {
  ReviewData data;
  for (const SlamRunner& runner : runners_) {
    data.tracks.push_back({runner.filter().name(), runner.trajectory()});
  }
  if (!runners_.empty()) data.truth = runners_.front().truth();
  data.laser = laser_;
  data.vo = vo_;
  return data;
}

}  // namespace tankside::core
