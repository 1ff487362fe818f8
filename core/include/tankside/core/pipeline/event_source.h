#pragma once
// Where the pipeline's events come from (architecture.md, "The station's spine"): the
// simulated trial, a mission log or text log played back, or the live vehicle link. One
// consumer pulls from a source on its own thread; the station, `slam`, `eval` and
// `deadreckon` all consume sources the same way.
//
// Two kinds of source, told apart by SourceDescription::live:
// - A live source (the vehicle link, the real-time simulated trial) produces whether or not
//   the consumer keeps up: a camera frame that a newer one of the same camera replaces
//   before it was pulled is dropped and counted; headings, odometry and every other event
//   are kept, in order, in a bounded queue whose overflow is counted.
// - A recorded source (a log) never drops: it paces its events to the chosen rate and, when
//   the consumer is slower, waits for it (the replay runs slower and says so in
//   SourceStatus::lagging). With the same parameters and seed it yields the same events,
//   so a replay gives the same numbers bit for bit wherever it runs.
//
// Times are on the vehicle's clock (EventHeader::capture).

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/model/pose2.h"
#include "tankside/core/model/sensor_event.h"
#include "tankside/core/model/stamp.h"

namespace tankside::core {

// What is known of a source before its first event.
struct SourceDescription {
  std::string kind;  // "simulation", "mission_log", "text_log", "vehicle_link"
  std::string name;  // the scenario, the file, the endpoint: for titles and messages
  bool live = false;
  bool seekable = false;
  std::optional<Stamp> first_stamp;  // the span of a recorded source
  std::optional<Stamp> last_stamp;
  std::optional<Pose2> initial_pose;           // where the estimate starts (scenario start, first truth)
  std::optional<CameraModel> forward_camera;   // the calibration the rangefinder must use
  // The tank's walls and obstacles in the world frame (simulation), for display only.
  std::vector<std::vector<Eigen::Vector2d>> outline_m;
};

// One pull from a source.
struct SourceItem {
  enum class Kind {
    kNone,     // nothing arrived within the timeout (or the source is paused)
    kEvent,    // `event` is the next event
    kRestart,  // the stream begins again (a new lap, a seek): start afresh from restart_pose
    kEnd,      // a recorded source has no more events (until a seek)
  };
  Kind kind = Kind::kNone;
  std::optional<SensorEvent> event;
  Pose2 restart_pose{};
};

struct SourceStatus {
  std::optional<Stamp> time;     // capture stamp of the last event handed out
  double rate = 1.0;             // playback rate asked for (recorded sources)
  bool paused = false;
  bool lagging = false;          // the consumer is slower than the rate asked for
  std::uint64_t dropped_frames = 0;  // live: camera frames replaced before they were pulled
  std::uint64_t queue_overflows = 0; // live: non-frame events lost to a full queue (must stay 0)
  bool ended = false;                 // a recorded source handed out its last event
  std::vector<std::string> problems;  // what was skipped while reading, and why
  std::string error;                  // why the source stopped, if it did
};

class EventSource {
 public:
  virtual ~EventSource() = default;

  virtual SourceDescription describe() const = 0;

  // The next item, waiting at most `timeout`. Called from one consumer thread only.
  virtual SourceItem next(std::chrono::milliseconds timeout) = 0;

  // Any thread.
  virtual SourceStatus status() const = 0;
  // Wakes a next() that is waiting, so the consumer can stop.
  virtual void interrupt() = 0;

  // Playback controls, any thread; a source that is not seekable ignores them. A seek makes
  // the following next() return kRestart (from the pose known at that time, or the initial
  // pose), then the events from the recorded position on: the first is the first event
  // captured at or after `to`.
  virtual void setPaused(bool /*paused*/) {}
  virtual void setRate(double /*rate*/) {}
  virtual void seek(Stamp /*to*/) {}
  // While paused: release exactly the next event.
  virtual void stepOnce() {}
  // Hand out the events captured before `until` at once, without pacing and even while
  // paused, then pace again from there: a consumer re-running the stretch between a
  // checkpoint and a seek's target. Called after seek().
  virtual void fastForwardTo(Stamp /*until*/) {}
  // Ends a fastForwardTo() before its time: the next event is paced (or held, when paused).
  virtual void cancelFastForward() {}
};

}  // namespace tankside::core
