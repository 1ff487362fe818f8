#include "tankside/core/pipeline/state_history.h"

#include <algorithm>
#include <iterator>

namespace tankside::core {

namespace {

std::size_t matBytes(const cv::Mat& m) { return m.empty() ? 0 : m.total() * m.elemSize(); }

std::size_t snapshotBytes(const Snapshot& s) {
  std::size_t bytes = sizeof(Snapshot);
  bytes += s.landmarks.capacity() * sizeof(LandmarkEstimate);
  bytes += s.particles.capacity() * sizeof(ParticleState);
  bytes += s.scan.readings.capacity() * sizeof(RangeReading);
  bytes += s.lines.capacity() * sizeof(LineFeature);
  bytes += s.corners.capacity() * sizeof(CornerFeature);
  bytes += s.links.capacity() * sizeof(AssociationLink);
  for (const std::string& n : s.diagnostics.notes) bytes += sizeof(std::string) + n.capacity();
  return bytes;
}

std::size_t laserBytes(const LaserScan* laser) {
  return laser == nullptr ? 0 : sizeof(LaserScan) + laser->segments.capacity() * sizeof(LaserSegment);
}

std::size_t pictureBytes(const StationState& state) {
  std::size_t bytes = 0;
  if (state.forward) bytes += sizeof(ForwardFrame) + matBytes(state.forward->image_bgr);
  if (state.downward) bytes += sizeof(DownwardFrame) + matBytes(state.downward->image);
  return bytes;
}

// Pictures are shared by the states between two frames: counted with the first of them.
std::size_t newPictureBytes(const StationState& state, const StationState* previous) {
  std::size_t bytes = 0;
  if (state.forward && (previous == nullptr || previous->forward != state.forward)) {
    bytes += sizeof(ForwardFrame) + matBytes(state.forward->image_bgr);
  }
  if (state.downward && (previous == nullptr || previous->downward != state.downward)) {
    bytes += sizeof(DownwardFrame) + matBytes(state.downward->image);
  }
  return bytes;
}

// A state without its pictures (its overlay, estimate and counters stay), and without its
// particle cloud unless `keep_cloud`.
StationStatePtr lightened(const StationState& state, bool keep_cloud) {
  auto light = std::make_shared<StationState>(state);
  light->forward.reset();
  light->downward.reset();
  if (!keep_cloud && state.snapshot && !state.snapshot->particles.empty()) {
    auto snapshot = std::make_shared<Snapshot>(*state.snapshot);
    std::vector<ParticleState>().swap(snapshot->particles);  // frees the cloud's memory, not only its size
    light->snapshot = std::move(snapshot);
    light->cloud_thinned = true;
  }
  return light;
}

std::int64_t cloudInterval(Stamp t, std::int64_t interval_ns) {
  const std::int64_t ns = t.nanoseconds();
  return ns >= 0 ? ns / interval_ns : (ns - interval_ns + 1) / interval_ns;
}

}  // namespace

std::size_t stateBytes(const StationState& state, bool with_pictures) {
  std::size_t bytes = sizeof(StationState) + laserBytes(state.laser.get());
  if (state.snapshot) bytes += snapshotBytes(*state.snapshot);
  for (const auto& [module, reason] : state.refusals) bytes += module.capacity() + reason.capacity() + 64;
  if (with_pictures) bytes += pictureBytes(state);
  return bytes;
}

std::size_t checkpointBytes(const StateHistory::Checkpoint& checkpoint) {
  std::size_t bytes = sizeof(StateHistory::Checkpoint);
  if (checkpoint.pipeline) {
    const SensorPipeline& p = *checkpoint.pipeline;
    bytes += sizeof(SensorPipeline);
    for (std::size_t i = 0; i < p.filterCount(); ++i) {
      bytes += sizeof(SlamRunner) + p.runner(i).trajectory().capacity() * sizeof(TrajectoryRow) +
               p.runner(i).truth().capacity() * sizeof(TruthSample);
    }
    bytes += snapshotBytes(*p.snapshot());
    // The visual odometry keeps two prepared frames of about three float images each.
    if (checkpoint.downward) bytes += 2 * 3 * checkpoint.downward->image.total() * sizeof(float);
  }
  return bytes;
}

StateHistory::StateHistory(StateHistoryOptions options) : options_(options) {}

void StateHistory::add(StationStatePtr state) {
  if (!state) return;
  const std::lock_guard lock(mutex_);
  if (!entries_.empty() && state->stamp < entries_.back().state->stamp) {
    const Stamp t = state->stamp;
    const auto first_later = std::upper_bound(entries_.begin(), entries_.end(), t,
                                              [](Stamp s, const Entry& e) { return s < e.state->stamp; });
    entries_.erase(first_later, entries_.end());
    track_.erase(std::upper_bound(track_.begin(), track_.end(), t,
                                  [](Stamp s, const TrackPoint& p) { return s < p.stamp; }),
                 track_.end());
    light_upto_ = std::min(light_upto_, entries_.size());
    recountLocked();
  }
  Entry entry;
  entry.bytes = stateBytes(*state, false);
  entry.picture_bytes = newPictureBytes(*state, entries_.empty() ? nullptr : entries_.back().state.get());
  if (state->snapshot) {
    if (track_.size() == track_.capacity()) bytes_ += track_.capacity() * sizeof(TrackPoint);  // it will double
    track_.push_back({state->stamp, state->snapshot->world_from_body, state->snapshot->truth});
  }
  entry.state = std::move(state);
  bytes_ += entry.bytes + entry.picture_bytes;
  entries_.push_back(std::move(entry));
  keepWithinBoundsLocked();
  ++revision_;
}

void StateHistory::recountLocked() {
  bytes_ = track_.capacity() * sizeof(TrackPoint);
  const StationState* previous = nullptr;
  for (Entry& e : entries_) {
    e.bytes = stateBytes(*e.state, false);
    e.picture_bytes = e.light ? 0 : newPictureBytes(*e.state, previous);
    bytes_ += e.bytes + e.picture_bytes;
    previous = e.state.get();
  }
  for (std::size_t b : checkpoint_bytes_) bytes_ += b;
}

void StateHistory::keepWithinBoundsLocked() {
  bool changed = false;
  const auto interval_ns = static_cast<std::int64_t>(options_.cloud_interval_s * 1e9);
  const auto lightenNext = [this, interval_ns] {
    Entry& e = entries_[light_upto_];
    if (!e.light) {
      // The first state of each cloud interval keeps its cloud.
      const bool keep_cloud =
          interval_ns <= 0 || light_upto_ == 0 ||
          cloudInterval(entries_[light_upto_ - 1].state->stamp, interval_ns) != cloudInterval(e.state->stamp, interval_ns);
      e.state = lightened(*e.state, keep_cloud);
      e.light = true;
      bytes_ -= e.picture_bytes + e.bytes;
      e.bytes = stateBytes(*e.state, false);
      bytes_ += e.bytes;
      e.picture_bytes = 0;
    }
    ++light_upto_;
  };
  if (!entries_.empty()) {
    const Stamp newest = entries_.back().state->stamp;
    const auto window_ns = static_cast<std::int64_t>(options_.picture_window_s * 1e9);
    while (light_upto_ < entries_.size() && newest - entries_[light_upto_].state->stamp > window_ns) lightenNext();
    // Over the budget, pictures go first (the newest state keeps its own).
    while (bytes_ > options_.max_bytes && light_upto_ + 1 < entries_.size()) lightenNext();
  }
  if (checkpoints_.size() > options_.max_checkpoints && checkpoints_.size() > 2) {
    std::vector<Checkpoint> kept;
    std::vector<std::size_t> kept_bytes;
    for (std::size_t i = 0; i < checkpoints_.size(); ++i) {
      if (i % 2 == 0 || i + 1 == checkpoints_.size()) {
        kept.push_back(std::move(checkpoints_[i]));
        kept_bytes.push_back(checkpoint_bytes_[i]);
      }
    }
    checkpoints_ = std::move(kept);
    checkpoint_bytes_ = std::move(kept_bytes);
    changed = true;
  }
  if (changed) recountLocked();
  // Past the budget, every other light state goes (the newest pictured ones stay).
  while (bytes_ > options_.max_bytes && light_upto_ > 2) {
    std::vector<Entry> kept;
    kept.reserve(entries_.size());
    std::size_t new_light_upto = 0;
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      if (i < light_upto_ && i % 2 == 1) continue;
      if (i < light_upto_) ++new_light_upto;
      kept.push_back(std::move(entries_[i]));
    }
    entries_ = std::move(kept);
    light_upto_ = new_light_upto;
    recountLocked();
  }
}

void StateHistory::addCheckpoint(Checkpoint checkpoint) {
  const std::size_t bytes = checkpointBytes(checkpoint);
  const std::lock_guard lock(mutex_);
  const auto at = std::lower_bound(checkpoints_.begin(), checkpoints_.end(), checkpoint.stamp,
                                   [](const Checkpoint& c, Stamp s) { return c.stamp < s; });
  const auto index = static_cast<std::size_t>(at - checkpoints_.begin());
  if (at != checkpoints_.end() && at->stamp == checkpoint.stamp) {
    bytes_ -= checkpoint_bytes_[index];
    *at = std::move(checkpoint);
    checkpoint_bytes_[index] = bytes;
  } else {
    checkpoints_.insert(at, std::move(checkpoint));
    checkpoint_bytes_.insert(checkpoint_bytes_.begin() + static_cast<std::ptrdiff_t>(index), bytes);
  }
  bytes_ += bytes;
  keepWithinBoundsLocked();
  ++revision_;
}

std::optional<StateHistory::Checkpoint> StateHistory::checkpointAtOrBefore(Stamp t) const {
  const std::lock_guard lock(mutex_);
  const auto after = std::upper_bound(checkpoints_.begin(), checkpoints_.end(), t,
                                      [](Stamp s, const Checkpoint& c) { return s < c.stamp; });
  if (after == checkpoints_.begin()) return std::nullopt;
  return *(after - 1);
}

void StateHistory::truncateFrom(Stamp t) {
  const std::lock_guard lock(mutex_);
  entries_.erase(std::lower_bound(entries_.begin(), entries_.end(), t,
                                  [](const Entry& e, Stamp s) { return e.state->stamp < s; }),
                 entries_.end());
  track_.erase(std::lower_bound(track_.begin(), track_.end(), t,
                                [](const TrackPoint& p, Stamp s) { return p.stamp < s; }),
               track_.end());
  const auto first_cut = std::lower_bound(checkpoints_.begin(), checkpoints_.end(), t,
                                          [](const Checkpoint& c, Stamp s) { return c.stamp < s; });
  checkpoint_bytes_.resize(static_cast<std::size_t>(first_cut - checkpoints_.begin()));
  checkpoints_.erase(first_cut, checkpoints_.end());
  light_upto_ = std::min(light_upto_, entries_.size());
  recountLocked();
  ++revision_;
}

void StateHistory::clear() {
  const std::lock_guard lock(mutex_);
  entries_.clear();
  track_.clear();
  checkpoints_.clear();
  checkpoint_bytes_.clear();
  light_upto_ = 0;
  bytes_ = 0;
  ++revision_;
}

StationStatePtr StateHistory::at(Stamp t) const {
  const std::lock_guard lock(mutex_);
  if (entries_.empty()) return nullptr;
  const auto after = std::upper_bound(entries_.begin(), entries_.end(), t,
                                      [](Stamp s, const Entry& e) { return s < e.state->stamp; });
  return after == entries_.begin() ? entries_.front().state : (after - 1)->state;
}

SnapshotPtr StateHistory::cloudAt(Stamp t) const {
  const std::lock_guard lock(mutex_);
  if (entries_.empty()) return nullptr;
  const auto reach_ns = static_cast<std::int64_t>(2.0 * std::max(options_.cloud_interval_s, 0.0) * 1e9);
  const auto hasCloud = [](const Entry& e) { return e.state->snapshot && !e.state->snapshot->particles.empty(); };
  const auto after = std::upper_bound(entries_.begin(), entries_.end(), t,
                                      [](Stamp s, const Entry& e) { return s < e.state->stamp; });
  // The nearest kept cloud on either side, looking no further than reach_ns.
  auto before = after;
  while (before != entries_.begin() && t - std::prev(before)->state->stamp <= reach_ns) {
    --before;
    if (hasCloud(*before)) break;
  }
  const bool found_before = before != after && hasCloud(*before);
  auto later = after;
  while (later != entries_.end() && later->state->stamp - t <= reach_ns && !hasCloud(*later)) ++later;
  const bool found_later = later != entries_.end() && later->state->stamp - t <= reach_ns && hasCloud(*later);
  if (found_before && (!found_later || t - before->state->stamp <= later->state->stamp - t)) {
    return before->state->snapshot;
  }
  return found_later ? later->state->snapshot : nullptr;
}

StationStatePtr StateHistory::after(Stamp t) const {
  const std::lock_guard lock(mutex_);
  const auto later = std::upper_bound(entries_.begin(), entries_.end(), t,
                                      [](Stamp s, const Entry& e) { return s < e.state->stamp; });
  return later == entries_.end() ? nullptr : later->state;
}

StationStatePtr StateHistory::newest() const {
  const std::lock_guard lock(mutex_);
  return entries_.empty() ? nullptr : entries_.back().state;
}

std::optional<Stamp> StateHistory::firstStamp() const {
  const std::lock_guard lock(mutex_);
  if (entries_.empty()) return std::nullopt;
  return entries_.front().state->stamp;
}

std::optional<Stamp> StateHistory::lastStamp() const {
  const std::lock_guard lock(mutex_);
  if (entries_.empty()) return std::nullopt;
  return entries_.back().state->stamp;
}

std::vector<StateHistory::TrackPoint> StateHistory::track(Stamp until) const {
  const std::lock_guard lock(mutex_);
  const auto end = std::upper_bound(track_.begin(), track_.end(), until,
                                    [](Stamp s, const TrackPoint& p) { return s < p.stamp; });
  return {track_.begin(), end};
}

std::size_t StateHistory::size() const {
  const std::lock_guard lock(mutex_);
  return entries_.size();
}

std::size_t StateHistory::checkpointCount() const {
  const std::lock_guard lock(mutex_);
  return checkpoints_.size();
}

std::size_t StateHistory::bytes() const {
  const std::lock_guard lock(mutex_);
  return bytes_;
}

StateHistory::Usage StateHistory::usage() const {
  const std::lock_guard lock(mutex_);
  Usage u;
  for (const Entry& e : entries_) {
    u.states += e.bytes;
    u.pictures += e.picture_bytes;
  }
  u.track = track_.capacity() * sizeof(TrackPoint);
  for (std::size_t b : checkpoint_bytes_) u.checkpoints += b;
  return u;
}

std::uint64_t StateHistory::revision() const {
  const std::lock_guard lock(mutex_);
  return revision_;
}

}  // namespace tankside::core
