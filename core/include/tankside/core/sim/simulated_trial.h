#pragma once
// A simulated tank trial: the vehicle driving a scenario, producing the same sensor events a
// real vehicle does (forward and downward frames, compass headings) plus the ground truth
// (poses at truth_rate_hz, landmark corners once at the start), in capture-time order.
//
// Time starts at 0 s. Each stream k-th event is captured at k / rate; ties go in the order
// landmarks, truth, heading, forward frame, downward frame. The vehicle is integrated on a
// fixed 1 ms grid, so its trajectory does not depend on the sensor rates; an event between
// grid points sees the state advanced exactly to its own capture time.
//
// Per-frame truth (true depths, true floor shift) comes beside the event that it describes,
// never inside a SensorEvent, so nothing that consumes events can read it by accident.
//
// With timing jitter or compass latency (sim_options.h), a sensor samples the vehicle at an
// instant other than its stamp: the trial then integrates a few milliseconds ahead of the
// events it hands out and keeps the recent states, interpolating between grid points. Ground
// truth poses stay exact at their stamps.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "tankside/core/model/sensor_event.h"
#include "tankside/core/sim/camera_controls.h"
#include "tankside/core/sim/frame_truth.h"
#include "tankside/core/sim/scenario.h"
#include "tankside/core/sim/sim_options.h"
#include "tankside/core/sim/tank_geometry.h"
#include "tankside/core/sim/vehicle_model.h"

namespace tankside::core {

struct TrialEvent {
  SensorEvent event;
  std::optional<ForwardFrameTruth> forward_truth;    // with every forward frame
  std::optional<DownwardFrameTruth> downward_truth;  // with every downward frame
};

class SimulatedTrial {
 public:
  // Throws std::invalid_argument for a bad scenario or options.
  SimulatedTrial(const Scenario& scenario, const SimOptions& options);
  ~SimulatedTrial();
  SimulatedTrial(const SimulatedTrial&) = delete;
  SimulatedTrial& operator=(const SimulatedTrial&) = delete;

  // The next event in capture order, or nullopt once the trial's duration has passed.
  std::optional<TrialEvent> next();
  // Every remaining event captured at or before `until`.
  std::vector<TrialEvent> runUntil(Stamp until);

  // The pilot takes over (control becomes kPilot): the command's thrust applies from the
  // current simulation time until the next command, or until pilot_timeout_s passes.
  void setPilotCommand(const PilotCommand& command);
  // The pilot lets go: the vehicle drives the route again from where it is.
  void followRoute() { options_.control = SimControl::kRoute; }
  // The cameras' runtime controls (lasers on or off, exposure), from the next frame rendered
  // on. Throws std::invalid_argument for controls that check() refuses.
  void setCameraControls(const CameraControls& controls);
  const CameraControls& cameraControls() const { return camera_controls_; }
  // The thrust the vehicle is under (route follower or pilot), held over the current 1 ms step.
  const ThrustCommand& thrust() const { return command_; }

  bool finished() const;
  Stamp end() const { return end_; }
  // The capture time of the most recent event handed out.
  Stamp now() const { return now_; }
  // The vehicle at now().
  const VehicleState& vehicle() const { return event_state_; }
  double distanceTravelledM() const { return distance_m_; }
  const Scenario& scenario() const { return scenario_; }
  const TankGeometry& tank() const { return tank_; }
  const SimOptions& options() const { return options_; }
  // True when the vehicle is driving the route and has reached its last waypoint.
  bool routeFinished() const;

 private:
  enum Stream { kLandmarks = 0, kTruth, kHeading, kForward, kDownward, kStreamCount };
  struct Renderers;

  Stamp streamTime(int stream) const;
  void advanceTo(Stamp t);
  void stepGrid();
  // The vehicle at `t`, from the kept history (only when keepsHistory()).
  VehicleState stateAt(Stamp t) const;
  bool keepsHistory() const { return history_margin_ns_ > 0 || history_span_ns_ > 0; }
  // A camera frame or compass reading's offset from its stamp (0 without jitter).
  std::int64_t jitterNs();
  ThrustCommand commandFor(const VehicleState& state);
  EventHeader headerFor(Stamp capture, int stream);

  Scenario scenario_;
  SimOptions options_;
  TankGeometry tank_;
  VehicleModel vehicle_model_;
  std::unique_ptr<Renderers> renderers_;

  Stamp end_;
  Stamp now_;
  std::int64_t counts_[kStreamCount] = {};
  double rates_hz_[kStreamCount] = {};
  bool enabled_[kStreamCount] = {};

  VehicleState state_;        // on the 1 ms grid, at grid_time_
  Stamp grid_time_;
  ThrustCommand command_;     // held over the current grid step
  VehicleState event_state_;  // at now_
  double distance_m_ = 0.0;

  CameraControls camera_controls_;

  PilotCommand pilot_command_;
  Stamp pilot_command_time_;
  bool has_pilot_command_ = false;

  std::optional<Pose2> previous_downward_pose_;
  DownwardView previous_downward_view_;

  std::int64_t history_margin_ns_ = 0;  // the grid runs this far ahead of the events
  std::int64_t history_span_ns_ = 0;    // and keeps this much behind them
  std::deque<std::pair<Stamp, VehicleState>> history_;
};

}  // namespace tankside::core
