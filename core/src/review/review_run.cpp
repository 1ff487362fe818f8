#include "tankside/core/review/review_run.h"

#include <limits>

namespace tankside::core {

void ReviewRun::observe(const SensorEvent& event, const SensorPipeline& pipeline) {
  const Stamp capture = headerOf(event).capture;
  if (!first_stamp_) first_stamp_ = capture;
  last_stamp_ = capture;
  ++event_counts_[eventKindName(event)];
  if (const auto* landmark = std::get_if<GroundTruthLandmark>(&event)) {
    true_landmarks_[landmark->id] = landmark->position_m;
  }
  const PerceptionStage& perception = pipeline.perception();
  const PerceptionCounts& now = perception.counts();
  if (now.forward_frames > seen_.forward_frames && now.forward_frames_refused == seen_.forward_frames_refused &&
      perception.lastLaserScan()) {
    LaserRangeSample sample;
    sample.t_s = capture.seconds();
    for (const LaserSegment& s : perception.lastLaserScan()->segments) {
      sample.range_m.push_back(s.valid() ? s.range_m : std::numeric_limits<double>::quiet_NaN());
    }
    laser_.push_back(std::move(sample));
  }
  seen_ = now;
  const VisualOdometryStage& vo = perception.visualOdometry();
  if (vo.counts().frames > vo_frames_seen_ && vo.lastResult().has_reference) {
    vo_.push_back({capture.seconds(), vo.lastResult().shift.score, vo.lastResult().shift.valid});
  }
  vo_frames_seen_ = vo.counts().frames;
}

ReviewData ReviewRun::data(const SensorPipeline& pipeline) const {
  ReviewData data;
  for (std::size_t i = 0; i < pipeline.filterCount(); ++i) {
    const SlamRunner& runner = pipeline.runner(i);
    data.tracks.push_back({runner.filter().name(), runner.trajectory()});
  }
  if (pipeline.filterCount() > 0) data.truth = pipeline.runner(0).truth();
  data.laser = laser_;
  data.vo = vo_;
  return data;
}

}  // namespace tankside::core
