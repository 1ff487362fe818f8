#include "tankside/core/sim/simulated_trial.h"

#include <cmath>
#include <limits>

#include "tankside/core/sim/compass_model.h"
#include "tankside/core/sim/downward_camera_renderer.h"
#include "tankside/core/sim/floor_texture.h"
#include "tankside/core/sim/forward_camera_renderer.h"
#include "tankside/core/sim/route_follower.h"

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
};

SimulatedTrial::SimulatedTrial(const Scenario& scenario, const SimOptions& options)
    : scenario_(scenario),
      options_(options),
      tank_(scenario_),
      vehicle_model_(options_.vehicle, &tank_) {
  options_.check();
  const std::uint64_t seed = options_.seed;
  renderers_ = std::make_unique<Renderers>(Renderers{
      std::nullopt, CompassModel(options_.compass, deriveSeed(seed, 10)), nullptr, nullptr, nullptr});
  const double cruise = options_.cruise_speed_mps > 0.0 ? options_.cruise_speed_mps : scenario_.cruise_speed_mps;
  renderers_->route.emplace(scenario_.waypoints_m, cruise, options_.vehicle, options_.route);
  if (options_.forward_enabled) {
    renderers_->forward = std::make_unique<ForwardCameraRenderer>(options_.forward, tank_, deriveSeed(seed, 11));
  }
  if (options_.downward_enabled) {
    renderers_->floor = std::make_unique<FloorTexture>(options_.floor, tank_.boundsMin(), tank_.boundsMax(),
                                                       deriveSeed(seed, 12));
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

void SimulatedTrial::setPilotCommand(const PilotCommand& command) {
  options_.control = SimControl::kPilot;
  pilot_command_ = command;
  pilot_command_time_ = grid_time_;
  has_pilot_command_ = true;
}

void SimulatedTrial::advanceTo(Stamp t) {
  while (t - grid_time_ >= kGridStepNs) {
    command_ = commandFor(state_);
    const VehicleState next = vehicle_model_.step(state_, command_, kGridStepNs * 1e-9);
    distance_m_ += (next.world_from_body.translation() - state_.world_from_body.translation()).norm();
    state_ = next;
    grid_time_ = grid_time_ + kGridStepNs;
  }
  const std::int64_t rest_ns = t - grid_time_;
  event_state_ = rest_ns > 0 ? vehicle_model_.step(state_, commandFor(state_), rest_ns * 1e-9) : state_;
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
  for (int s = 0; s < kStreamCount; ++s) {
    const Stamp ts = streamTime(s);
    if (ts < t) {
      t = ts;
      stream = s;
    }
  }
  if (stream < 0 || t > end_) return std::nullopt;
  advanceTo(t);
  now_ = t;
  const Pose2& pose = event_state_.world_from_body;
  switch (stream) {
    case kLandmarks: {
      const CornerLandmark& corner = tank_.corners()[static_cast<std::size_t>(counts_[kLandmarks])];
      return TrialEvent{GroundTruthLandmark{headerFor(t, stream), corner.id, corner.position_m}, {}, {}};
    }
    case kTruth:
      return TrialEvent{GroundTruthPose{headerFor(t, stream), pose}, {}, {}};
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
      const Eigen::Vector2d velocity(event_state_.surge_mps, event_state_.sway_mps);
      DownwardFrame frame{headerFor(t, stream), renderers_->downward->render(pose, velocity)};
      DownwardFrameTruth truth;
      truth.capture = t;
      truth.sequence = frame.header.sequence;
      truth.world_from_body = pose;
      truth.m_per_px = options_.downward.metresPerPixel();
      if (previous_downward_pose_) {
        truth.has_previous = true;
        truth.shift = renderers_->downward->trueShift(*previous_downward_pose_, pose);
      }
      previous_downward_pose_ = pose;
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
