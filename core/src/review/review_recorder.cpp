#include "tankside/core/review/review_recorder.h"

#include <limits>

namespace tankside::core {

FilterTrack& ReviewRecorder::track(const std::string& filter) {
  for (FilterTrack& t : data_.tracks) {
    if (t.filter == filter) return t;
  }
  data_.tracks.push_back({filter, {}});
  return data_.tracks.back();
}

void ReviewRecorder::record(const Snapshot& snapshot, const LaserScan* laser, const VoFrameResult* vo) {
  if (last_stamp_ && snapshot.stamp <= *last_stamp_) return;
  last_stamp_ = snapshot.stamp;
  const double t_s = snapshot.stamp.seconds();
  track(snapshot.filter.empty() ? std::string("estimate") : snapshot.filter)
      .rows.push_back({t_s, snapshot.world_from_body, snapshot.pose_covariance});
  if (snapshot.dead_reckoning) {
    track("deadreckon").rows.push_back({t_s, *snapshot.dead_reckoning, snapshot.dead_reckoning_covariance});
  }
  // The truth published with a state is the last sample the pipeline had, taken as of the
  // state's time.
  if (snapshot.truth) data_.truth.push_back({t_s, *snapshot.truth});
  if (laser != nullptr) {
    LaserRangeSample sample{t_s, {}};
    for (const LaserSegment& s : laser->segments) {
      sample.range_m.push_back(s.valid() ? s.range_m : std::numeric_limits<double>::quiet_NaN());
    }
    data_.laser.push_back(std::move(sample));
  }
  if (vo != nullptr && vo->has_reference && (!last_vo_capture_ || vo->header.capture > *last_vo_capture_)) {
    last_vo_capture_ = vo->header.capture;
    data_.vo.push_back({vo->header.capture.seconds(), vo->shift.score, vo->shift.valid});
  }
}

void ReviewRecorder::clear() {
  data_ = ReviewData{};
  last_stamp_.reset();
  last_vo_capture_.reset();
}

const FilterTrack* ReviewRecorder::estimateTrack() const {
  for (const FilterTrack& t : data_.tracks) {
    if (t.filter != "deadreckon") return &t;
  }
  return nullptr;
}

const FilterTrack* ReviewRecorder::deadReckoningTrack() const {
  for (const FilterTrack& t : data_.tracks) {
    if (t.filter == "deadreckon") return &t;
  }
  return nullptr;
}

}  // namespace tankside::core
