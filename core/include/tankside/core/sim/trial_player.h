#pragma once
// Plays a simulated trial in real time on its own thread, the way a vehicle delivers its
// streams: the station takes the newest camera frames (older ones are dropped and counted,
// never queued) and the newest state, whenever it is ready to draw. When the trial ends it
// starts again with the next seed, so the demo keeps running.

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/model/sensor_event.h"
#include "tankside/core/sim/scenario.h"
#include "tankside/core/sim/sim_options.h"

namespace tankside::core {

struct TrialView {
  std::optional<ForwardFrame> forward;    // newest forward frame not yet taken
  std::optional<DownwardFrame> downward;  // newest downward frame not yet taken
  std::optional<Pose2> truth;             // newest true pose
  std::optional<double> heading_rad;      // newest compass reading
  std::vector<Eigen::Vector2d> new_track_m;  // true positions since the last take
  double sim_time_s = 0.0;
  std::uint64_t dropped_frames = 0;       // frames replaced before anyone took them
  int lap = 0;                            // how many times the trial restarted
  std::string error;                      // why the player stopped, if it did
};

class TrialPlayer {
 public:
  // Throws std::invalid_argument for a bad scenario or options (checked before the thread
  // starts).
  TrialPlayer(Scenario scenario, SimOptions options, double speed = 1.0);
  ~TrialPlayer();  // stops and joins the thread
  TrialPlayer(const TrialPlayer&) = delete;
  TrialPlayer& operator=(const TrialPlayer&) = delete;

  // Called on the player's thread for every event, and when a new lap starts (from the
  // scenario's start pose again). Set before start().
  using EventSink = std::function<void(const SensorEvent&)>;
  using LapSink = std::function<void(int lap, const Pose2& start)>;
  void setEventSink(EventSink sink) { event_sink_ = std::move(sink); }
  void setLapSink(LapSink sink) { lap_sink_ = std::move(sink); }

  void start();
  void stop();

  // Moves out what arrived since the last call (frames, track), copies the rest.
  TrialView take();
  const Scenario& scenario() const { return scenario_; }
  const SimOptions& options() const { return options_; }

 private:
  void run();
  void deliver(const SensorEvent& event);

  Scenario scenario_;
  SimOptions options_;
  double speed_;
  EventSink event_sink_;
  LapSink lap_sink_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  TrialView pending_;  // guarded by mutex_
};

}  // namespace tankside::core
