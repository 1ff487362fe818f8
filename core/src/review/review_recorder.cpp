#include "tankside/core/review/review_recorder.h"

#include <algorithm>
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

void ReviewRecorder::record(const StationState& state) {
  if (!state.snapshot) return;
  const LaserScan* laser = nullptr;
  if (state.laser && (!last_laser_capture_ || state.laser_stamp > *last_laser_capture_)) laser = state.laser.get();
  if (last_stamp_ && state.snapshot->stamp <= *last_stamp_) return;
  if (laser != nullptr) last_laser_capture_ = state.laser_stamp;
  record(*state.snapshot, laser, state.vo ? &*state.vo : nullptr);
}

void ReviewRecorder::recordHistory(const StateHistory& history) {
  clear();
  const std::optional<Stamp> last = history.lastStamp();
  if (!last) return;
  // The track lists the time of every state kept; at() gives the last state at that time.
  for (const StateHistory::TrackPoint& point : history.track(*last)) {
    if (last_stamp_ && point.stamp <= *last_stamp_) continue;
    if (const StationStatePtr state = history.at(point.stamp)) record(*state);
  }
}

void ReviewRecorder::extendWith(const ReviewData& earlier) {
  // Nothing recorded yet (a re-run from the very start): all of the earlier pass.
  const double after_s = last_stamp_ ? last_stamp_->seconds() : -std::numeric_limits<double>::infinity();
  for (const FilterTrack& t : earlier.tracks) {
    std::vector<TrajectoryRow>& rows = track(t.filter).rows;
    for (const TrajectoryRow& row : t.rows) {
      if (row.t_s > after_s) rows.push_back(row);
    }
  }
  for (const TruthSample& sample : earlier.truth) {
    if (sample.t_s > after_s) data_.truth.push_back(sample);
  }
  for (const LaserRangeSample& sample : earlier.laser) {
    if (sample.t_s > after_s) data_.laser.push_back(sample);
  }
  const double vo_after_s = last_vo_capture_ ? std::max(after_s, last_vo_capture_->seconds()) : after_s;
  for (const VoScoreSample& sample : earlier.vo) {
    if (sample.t_s > vo_after_s) data_.vo.push_back(sample);
  }
}

std::size_t ReviewRecorder::statesRecorded() const {
  const FilterTrack* track = estimateTrack();
  return track != nullptr ? track->rows.size() : 0;
}

void ReviewRecorder::clear() {
  data_ = ReviewData{};
  last_stamp_.reset();
  last_vo_capture_.reset();
  last_laser_capture_.reset();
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
