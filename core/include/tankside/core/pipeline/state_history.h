#pragma once
// The station's memory of a run (architecture.md, "The station's spine"): the states the
// pipeline worker published, by time, so that every view can show the state at any time of
// the log, and optional checkpoints (copies of the pipeline) from which a seek re-runs. A
// replay's pre-run fills it with every state of the log, so that a seek back is a lookup and
// needs no checkpoint; a state whose pictures were let go keeps their capture stamps, and a
// mission log gives them back (picture_recall.h).
//
// What a state costs (bench_state_history, a simulated minute): about 4 kB without its
// pictures with EKF SLAM (the rangefinder's segments, the scan, the landmarks, the notes),
// about 36 kB with FastSLAM's 1000 particles, 4 kB once its cloud is let go; each 640x480
// picture 0.9 MB. At 30 states a second that is 7.3 MB (EKF) or 12 MB (FastSLAM, one cloud
// kept per 0.5 s; 65 MB with every cloud) per minute of log, besides the pictures of the
// window (30 MB for 0.5 s of both cameras).
//
// Bounded: pictures are kept only for the newest picture_window_s of log time (older states
// keep their overlay, estimate and counters, not the camera images, and FastSLAM's particle
// cloud only in one state per cloud_interval_s); past max_bytes, older
// pictures go first, then every other state without pictures (the track stays whole); past
// max_checkpoints, every other checkpoint. bytes() is the history's own count of what it
// holds.
//
// Thread-safe: the worker adds, the station's views read.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "tankside/core/pipeline/sensor_pipeline.h"
#include "tankside/core/pipeline/station_state.h"

namespace tankside::core {

struct StateHistoryOptions {
  std::size_t max_bytes = std::size_t{256} << 20;
  // Both cameras' full-size pictures at 30 Hz take tens of MB per second of log.
  double picture_window_s = 2.0;
  std::size_t max_checkpoints = 720;
  // FastSLAM's particle clouds: a state that lets its pictures go keeps its cloud only when
  // it is the first state of its interval of log time (one cloud per interval); every state
  // keeps its pose, covariance, landmarks and metrics. 0: every state keeps its cloud.
  double cloud_interval_s = 0.5;
};

class StateHistory {
 public:
  struct Checkpoint {
    Stamp stamp;  // the pipeline before the first event captured at this time
    std::shared_ptr<const SensorPipeline> pipeline;
    std::shared_ptr<const ForwardFrame> forward;  // the frames and results it had last
    std::shared_ptr<const LaserScan> laser;
    Stamp laser_stamp;
    std::shared_ptr<const DownwardFrame> downward;
    std::optional<VoFrameResult> vo;
  };
  struct TrackPoint {
    Stamp stamp;
    Pose2 estimate;
    std::optional<Pose2> truth;
  };

  explicit StateHistory(StateHistoryOptions options = {});

  // In time order; a state earlier than the newest one first drops every later state.
  void add(StationStatePtr state);
  void addCheckpoint(Checkpoint checkpoint);
  std::optional<Checkpoint> checkpointAtOrBefore(Stamp t) const;
  // Drops the states and checkpoints at or after `t`.
  void truncateFrom(Stamp t);
  void clear();

  // The last state at or before `t` (the first one when `t` is earlier); null when empty.
  StationStatePtr at(Stamp t) const;
  // The snapshot of the kept particle cloud nearest in time to `t` (at most two cloud
  // intervals away, either side); null when there is none (EKF SLAM has no particles).
  SnapshotPtr cloudAt(Stamp t) const;
  // The first state later than `t`; null when there is none (the next step of a replay).
  StationStatePtr after(Stamp t) const;
  StationStatePtr newest() const;
  std::optional<Stamp> firstStamp() const;
  std::optional<Stamp> lastStamp() const;
  // The estimated (and true) positions of every state up to `until`.
  std::vector<TrackPoint> track(Stamp until) const;

  std::size_t size() const;
  std::size_t checkpointCount() const;
  std::size_t bytes() const;
  // bytes() by kind: the states without their pictures, the pictures (within the picture
  // window), the track, the checkpoints.
  struct Usage {
    std::size_t states = 0;
    std::size_t pictures = 0;
    std::size_t track = 0;
    std::size_t checkpoints = 0;
  };
  Usage usage() const;
  // Moves on every change, so a view can tell that its drawing is out of date.
  std::uint64_t revision() const;

 private:
  struct Entry {
    StationStatePtr state;
    std::size_t bytes = 0;          // without the pictures
    std::size_t picture_bytes = 0;  // the pictures this state was first to hold
    bool light = false;             // pictures let go
  };
  void keepWithinBoundsLocked();
  void recountLocked();

  StateHistoryOptions options_;
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
  std::vector<TrackPoint> track_;
  std::vector<Checkpoint> checkpoints_;
  std::vector<std::size_t> checkpoint_bytes_;
  std::size_t light_upto_ = 0;  // entries before this index are light
  std::size_t bytes_ = 0;
  std::uint64_t revision_ = 0;
};

// Estimated memory held by one state (its snapshot, overlay and, when `with_pictures`, its
// pictures) and by one checkpoint; what StateHistory::bytes() adds up.
std::size_t stateBytes(const StationState& state, bool with_pictures);
std::size_t checkpointBytes(const StateHistory::Checkpoint& checkpoint);

}  // namespace tankside::core
