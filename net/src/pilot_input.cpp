#include "tankside/net/pilot_input.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tankside::net {

namespace {

void requireIn(const char* name, double value, double lo, double hi, bool lo_open, bool hi_open) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && (hi_open ? value < hi : value <= hi);
  if (!ok) {
    throw std::invalid_argument(std::string("pilot: ") + name + " = " + std::to_string(value) + " is outside " +
                                (lo_open ? "(" : "[") + std::to_string(lo) + ", " + std::to_string(hi) +
                                (hi_open ? ")" : "]"));
  }
}

double clampUnit(double v) { return std::clamp(v, -1.0, 1.0); }

}  // namespace

void PilotInputOptions::check() const {
  requireIn("deadband", deadband, 0.0, 0.5, false, true);
  requireIn("expo", expo, 0.0, 1.0, false, false);
  requireIn("max_surge", max_surge, 0.0, 1.0, true, false);
  requireIn("max_sway", max_sway, 0.0, 1.0, true, false);
  requireIn("max_yaw_rate", max_yaw_rate, 0.0, 1.0, true, false);
  requireIn("send_rate_hz", send_rate_hz, 2.0, 50.0, false, false);
}

double shapeAxis(double raw, double deadband, double expo) {
  if (!std::isfinite(raw)) return 0.0;
  const double x = clampUnit(raw);
  const double magnitude = std::abs(x);
  if (magnitude <= deadband) return 0.0;
  const double u = (magnitude - deadband) / (1.0 - deadband);
  const double shaped = (1.0 - expo) * u + expo * u * u * u;
  return std::copysign(std::min(shaped, 1.0), x);
}

const char* pilotStopName(PilotStop stop) {
  switch (stop) {
    case PilotStop::kNone: return "none";
    case PilotStop::kStopKey: return "stop key";
    case PilotStop::kFocusLost: return "window lost focus";
    case PilotStop::kGamepadLost: return "gamepad disconnected";
    case PilotStop::kEnableReleased: return "enable released";
    case PilotStop::kRoleLost: return "pilot role lost";
  }
  return "unknown";
}

PilotInput::PilotInput(PilotInputOptions options) : options_(options) { options_.check(); }

void PilotInput::setOptions(const PilotInputOptions& options) {
  options.check();
  options_ = options;
}

void PilotInput::setAxes(PilotSource source, const SetPoint& raw) {
  const SetPoint clean{std::isfinite(raw.surge) ? clampUnit(raw.surge) : 0.0,
                       std::isfinite(raw.sway) ? clampUnit(raw.sway) : 0.0,
                       std::isfinite(raw.yaw_rate) ? clampUnit(raw.yaw_rate) : 0.0};
  (source == PilotSource::kKeyboard ? keyboard_ : gamepad_) = clean;
}

void PilotInput::setEnableHeld(PilotSource source, bool held) {
  const bool before = enableHeld();
  (source == PilotSource::kKeyboard ? enable_keyboard_ : enable_gamepad_) = held;
  const bool after = enableHeld();
  if (!before && after) {
    latched_ = false;  // a fresh press clears the stop
    last_stop_ = PilotStop::kNone;
  } else if (before && !after) {
    last_stop_ = PilotStop::kEnableReleased;
    requestImmediateZero();
  }
}

void PilotInput::stop(PilotStop reason) {
  latched_ = true;
  last_stop_ = reason;
  requestImmediateZero();
}

void PilotInput::focusLost() {
  keyboard_ = {};
  enable_keyboard_ = false;
  stop(PilotStop::kFocusLost);
}

void PilotInput::gamepadLost() {
  gamepad_ = {};
  enable_gamepad_ = false;
  stop(PilotStop::kGamepadLost);
}

bool PilotInput::active() const { return enableHeld() && !latched_; }

SetPoint PilotInput::command() const {
  if (!active()) return {};
  const double surge = clampUnit(keyboard_.surge + gamepad_.surge);
  const double sway = clampUnit(keyboard_.sway + gamepad_.sway);
  const double yaw = clampUnit(keyboard_.yaw_rate + gamepad_.yaw_rate);
  return {shapeAxis(surge, options_.deadband, options_.expo) * options_.max_surge,
          shapeAxis(sway, options_.deadband, options_.expo) * options_.max_sway,
          shapeAxis(yaw, options_.deadband, options_.expo) * options_.max_yaw_rate};
}

std::optional<PilotSend> PilotInput::poll(std::int64_t now_ns) {
  const auto period_ns = static_cast<std::int64_t>(1e9 / options_.send_rate_hz);
  if (immediate_zero_) {
    immediate_zero_ = false;
    sent_once_ = true;
    next_send_ns_ = now_ns + period_ns;
    return PilotSend{SetPoint{}, true};
  }
  if (sent_once_ && now_ns < next_send_ns_) return std::nullopt;
  // Keep the schedule fixed: a late poll does not shift the following sends, but a poll
  // later than a whole period starts the schedule again from now.
  next_send_ns_ = (sent_once_ && now_ns - next_send_ns_ < period_ns) ? next_send_ns_ + period_ns : now_ns + period_ns;
  sent_once_ = true;
  return PilotSend{command(), false};
}

}  // namespace tankside::net
