#include "tankside/core/sim/simulated_trial.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tankside/core/model/angle.h"
#include "tankside/core/sim/compass_model.h"
#include "tankside/core/sim/downward_camera_renderer.h"
#include "tankside/core/sim/floor_texture.h"
#include "tankside/core/sim/forward_camera_renderer.h"
#include "tankside/core/sim/route_follower.h"
#include "tankside/core/sim/vehicle_disturbance.h"

namespace tankside::core {

namespace {

constexpr std::int64_t kGridStepNs = 1'000'000;  // 1 ms
constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

}  // namespace

struct SimulatedTrial::Renderers {
  std::optional<RouteFollower> route;
  CompassModel compass;
  std::unique_ptr<ForwardCameraRenderer> forward;
  std::unique_ptr<FloorTexture> floor;
  std::unique_ptr<DownwardCameraRenderer> downward;
  VehicleDisturbance disturbance;
  SimRandom timing;  // jitter and dropped frames
};

SimulatedTrial::SimulatedTrial(const Scenario& scenario, const SimOptions& options)
    : scenario_(scenario),
      options_(options),
      tank_(scenario_),
      vehicle_model_(options_.vehicle, &tank_) {
  options_.check();
  const std::uint64_t seed = options_.seed;
  renderers_ = std::make_unique<Renderers>(Renderers{
      std::nullopt, CompassModel(options_.compass, deriveSeed(seed, 10)), nullptr, nullptr, nullptr,
      VehicleDisturbance(options_.disturbance, deriveSeed(seed, 14)), SimRandom(deriveSeed(seed, 15))});
  const double cruise = options_.cruise_speed_mps > 0.0 ? options_.cruise_speed_mps : scenario_.cruise_speed_mps;
  renderers_->route.emplace(scenario_.waypoints_m, cruise, options_.vehicle, options_.route);
  if (options_.forward_enabled) {
    renderers_->forward = std::make_unique<ForwardCameraRenderer>(options_.forward, tank_, deriveSeed(seed, 11));
  }
  if (options_.downward_enabled) {
    FloorTextureOptions floor = options_.floor;
    if (floor.pattern == FloorPattern::kScenario) {
      floor.pattern = scenario_.tiled_floor ? FloorPattern::kTiles : FloorPattern::kConcrete;
    }
    renderers_->floor =
        std::make_unique<FloorTexture>(floor, tank_.boundsMin(), tank_.boundsMax(), deriveSeed(seed, 12));
    renderers_->downward =
        std::make_unique<DownwardCameraRenderer>(options_.downward, *renderers_->floor, deriveSeed(seed, 13));
  }
  end_ = Stamp::fromSeconds(options_.duration_s > 0.0 ? options_.duration_s : scenario_.duration_s);
  rates_hz_[kTruth] = options_.truth_rate_hz;
  rates_hz_[kHeading] = options_.compass.rate_hz;
  rates_hz_[kForward] = options_.forward.rate_hz;
  rates_hz_[kDownward] = options_.downward.rate_hz;
  enabled_[kLandmarks] = enabled_[kTruth] = enabled_[kHeading] = true;
  enabled_[kForward] = options_.forward_enabled;
  enabled_[kDownward] = options_.downward_enabled;
  state_.world_from_body = scenario_.start;
  event_state_ = state_;
  history_margin_ns_ = std::llround(3.0 * options_.timing_jitter_s * 1e9);
  history_span_ns_ = history_margin_ns_ + std::llround(options_.compass.latency_s * 1e9);
  if (keepsHistory()) {
    history_span_ns_ += 2 * kGridStepNs;
    history_.emplace_back(grid_time_, state_);
  }
}

SimulatedTrial::~SimulatedTrial() = default;

Stamp SimulatedTrial::streamTime(int stream) const {
  if (!enabled_[stream]) return Stamp::fromNanoseconds(kNever);
  if (stream == kLandmarks) {
    return counts_[kLandmarks] < static_cast<std::int64_t>(tank_.corners().size())
               ? Stamp()
               : Stamp::fromNanoseconds(kNever);
  }
  return Stamp::fromNanoseconds(std::llround(static_cast<double>(counts_[stream]) * 1e9 / rates_hz_[stream]));
}

bool SimulatedTrial::finished() const {
  for (int s = 0; s < kStreamCount; ++s) {
    if (streamTime(s) <= end_) return false;
  }
  return true;
}

bool SimulatedTrial::routeFinished() const {
  return options_.control == SimControl::kRoute && renderers_->route->finished();
}

ThrustCommand SimulatedTrial::commandFor(const VehicleState& state) {
  if (options_.control == SimControl::kRoute) return renderers_->route->command(state);
  if (!has_pilot_command_ ||
      nanosecondsToSeconds(grid_time_ - pilot_command_time_) > options_.pilot_timeout_s) {
    return {};
  }
  return {pilot_command_.surge, pilot_command_.sway, pilot_command_.yaw_rate};
}

void SimulatedTrial::setCameraControls(const CameraControls& controls) {
  controls.check();
  if (renderers_->forward) {
    renderers_->forward->setLaserOn(0, controls.upper_laser_on);
    renderers_->forward->setLaserOn(1, controls.lower_laser_on);
    renderers_->forward->setExposure(controls.forward_exposure);
  }
  if (renderers_->downward) renderers_->downward->setExposure(controls.downward_exposure);
  camera_controls_ = controls;
}

void SimulatedTrial::setPilotCommand(const PilotCommand& command) {
  options_.control = SimControl::kPilot;
  pilot_command_ = command;
  pilot_command_time_ = grid_time_;
  has_pilot_command_ = true;
}

void SimulatedTrial::stepGrid() {
  command_ = commandFor(state_);
  const Eigen::Vector2d current = renderers_->disturbance.currentAt(grid_time_.seconds());
  const VehicleState next = vehicle_model_.step(state_, command_, kGridStepNs * 1e-9, current);
  distance_m_ += (next.world_from_body.translation() - state_.world_from_body.translation()).norm();
  state_ = next;
  grid_time_ = grid_time_ + kGridStepNs;
}

void SimulatedTrial::advanceTo(Stamp t) {
  if (keepsHistory()) {
    const Stamp ahead = t + (history_margin_ns_ + kGridStepNs);
    while (ahead - grid_time_ >= kGridStepNs) {
      stepGrid();
      history_.emplace_back(grid_time_, state_);
    }
    while (history_.size() > 2 && t - history_[1].first > history_span_ns_) history_.pop_front();
    event_state_ = stateAt(t);
    return;
  }
  while (t - grid_time_ >= kGridStepNs) stepGrid();
  const std::int64_t rest_ns = t - grid_time_;
  event_state_ = rest_ns > 0 ? vehicle_model_.step(state_, commandFor(state_), rest_ns * 1e-9) : state_;
}

VehicleState SimulatedTrial::stateAt(Stamp t) const {
  // Before the trial started the vehicle was where it started.
  if (t <= history_.front().first) return history_.front().second;
  if (t >= history_.back().first) return history_.back().second;
  // Grid points are 1 ms apart: the index is found directly.
  const std::size_t i = std::min(history_.size() - 2,
                                 static_cast<std::size_t>((t - history_.front().first) / kGridStepNs));
  const auto& [t0, s0] = history_[i];
  const auto& [t1, s1] = history_[i + 1];
  const double f = static_cast<double>(t - t0) / static_cast<double>(t1 - t0);
  VehicleState s = s0;
  const Pose2& p0 = s0.world_from_body;
  const Pose2& p1 = s1.world_from_body;
  s.world_from_body = Pose2(p0.x() + f * (p1.x() - p0.x()), p0.y() + f * (p1.y() - p0.y()),
                            wrapAngle(p0.theta() + f * wrapAngle(p1.theta() - p0.theta())));
  s.surge_mps += f * (s1.surge_mps - s0.surge_mps);
  s.sway_mps += f * (s1.sway_mps - s0.sway_mps);
  s.yaw_rate_radps += f * (s1.yaw_rate_radps - s0.yaw_rate_radps);
  return s;
}

std::int64_t SimulatedTrial::jitterNs() {
  if (options_.timing_jitter_s <= 0.0) return 0;
  const double j = std::clamp(renderers_->timing.gaussian(), -3.0, 3.0) * options_.timing_jitter_s;
  return std::llround(j * 1e9);
}

EventHeader SimulatedTrial::headerFor(Stamp capture, int stream) {
  EventHeader header;
  header.capture = capture;
  header.receive = capture + std::llround(options_.latency_s * 1e9);
  header.sequence = static_cast<std::uint64_t>(counts_[stream]);
  ++counts_[stream];
  return header;
}

std::optional<TrialEvent> SimulatedTrial::next() {
  int stream = -1;
  Stamp t = Stamp::fromNanoseconds(kNever);
  while (true) {
    stream = -1;
    t = Stamp::fromNanoseconds(kNever);
    for (int s = 0; s < kStreamCount; ++s) {
      const Stamp ts = streamTime(s);
      if (ts < t) {
        t = ts;
        stream = s;
      }
    }
    if (stream < 0 || t > end_) return std::nullopt;
    const bool camera = stream == kForward || stream == kDownward;
    if (!camera || options_.frame_drop_probability <= 0.0 ||
        !renderers_->timing.bernoulli(options_.frame_drop_probability)) {
      break;
    }
    ++counts_[stream];  // lost: its sequence number is skipped
  }
  advanceTo(t);
  now_ = t;
  // What the sensor itself sampled: the same instant unless its timing jitters (or, for the
  // compass, lags).
  VehicleState sensed = event_state_;
  if (keepsHistory() && stream != kLandmarks && stream != kTruth) {
    std::int64_t offset_ns = jitterNs();
    if (stream == kHeading) offset_ns -= std::llround(options_.compass.latency_s * 1e9);
    sensed = stateAt(t + offset_ns);
  }
  const Pose2& pose = sensed.world_from_body;
  switch (stream) {
    case kLandmarks: {
      const CornerLandmark& corner = tank_.corners()[static_cast<std::size_t>(counts_[kLandmarks])];
      return TrialEvent{GroundTruthLandmark{headerFor(t, stream), corner.id, corner.position_m}, {}, {}};
    }
    case kTruth:
      return TrialEvent{GroundTruthPose{headerFor(t, stream), event_state_.world_from_body}, {}, {}};
    case kHeading: {
      HeadingMeasurement heading{headerFor(t, stream), 0.0, 0.0};
      heading.heading_rad = renderers_->compass.measure(pose.theta(), tank_.distanceToWalls(pose.translation()));
      return TrialEvent{heading, {}, {}};
    }
    case kForward: {
      ForwardFrame frame{headerFor(t, stream), renderers_->forward->render(pose)};
      ForwardFrameTruth truth{t, frame.header.sequence, pose, renderers_->forward->trueDepths(pose)};
      return TrialEvent{std::move(frame), std::move(truth), {}};
    }
    default: {
      const Eigen::Vector2d velocity(sensed.surge_mps, sensed.sway_mps);
      const VehicleAttitude attitude = renderers_->disturbance.attitudeAt(t.seconds());
      const DownwardView view{attitude.altitude_offset_m, attitude.pitch_rad, attitude.roll_rad};
      DownwardFrame frame{headerFor(t, stream), renderers_->downward->render(pose, velocity, view)};
      DownwardFrameTruth truth;
      truth.capture = t;
      truth.sequence = frame.header.sequence;
      truth.world_from_body = pose;
      truth.m_per_px = renderers_->downward->metresPerPixel(view);
      if (previous_downward_pose_) {
        truth.has_previous = true;
        truth.shift = renderers_->downward->trueShift(*previous_downward_pose_, pose, previous_downward_view_, view);
      }
      previous_downward_pose_ = pose;
      previous_downward_view_ = view;
      return TrialEvent{std::move(frame), {}, std::move(truth)};
    }
  }
}

std::vector<TrialEvent> SimulatedTrial::runUntil(Stamp until) {
  std::vector<TrialEvent> events;
  while (true) {
    bool due = false;
    for (int s = 0; s < kStreamCount; ++s) due = due || (streamTime(s) <= until && streamTime(s) <= end_);
    if (!due) break;
    auto event = next();
    if (!event) break;
    events.push_back(std::move(*event));
  }
  return events;
}

}  // namespace tankside::core
