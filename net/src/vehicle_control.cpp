#include "tankside/net/vehicle_control.h"

#include <cmath>
#include <stdexcept>

namespace tankside::net {

const char* controlModeName(ControlMode mode) {
  switch (mode) {
    case ControlMode::kAutonomous: return "autonomous";
    case ControlMode::kPilot: return "pilot";
    case ControlMode::kFailsafe: return "failsafe";
  }
  return "unknown";
}

namespace {

std::int64_t toNs(double s, const char* what) {
  if (!std::isfinite(s) || !(s > 0.0) || s > 3600.0) {
    throw std::invalid_argument(std::string(what) + " " + std::to_string(s) + " s must be in (0, 3600]");
  }
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

bool inRange(double v) { return std::isfinite(v) && v >= -1.0 && v <= 1.0; }

}  // namespace

VehicleControl::VehicleControl(double command_timeout_s, double role_expiry_s)
    : command_timeout_ns_(toNs(command_timeout_s, "link.command_timeout_s")),
      role_expiry_ns_(toNs(role_expiry_s, "pilot role expiry")) {}

void VehicleControl::expire(std::int64_t now_ns) {
  if (!holder_.empty() && now_ns - holder_seen_ns_ > role_expiry_ns_) {
    holder_.clear();
    stopped_ = true;
    has_set_point_ = false;
  }
}

void VehicleControl::noteAlive(const std::string& station, std::int64_t now_ns) {
  expire(now_ns);
  if (!holder_.empty() && station == holder_) holder_seen_ns_ = now_ns;
}

Decision VehicleControl::take(const std::string& station, std::int64_t now_ns) {
  expire(now_ns);
  if (station.empty()) return {false, "a station without a name cannot take the pilot role"};
  if (holder_ == station) return {true, ""};
  if (!holder_.empty()) return {false, "the pilot role is held by '" + holder_ + "'; it must hand it over"};
  holder_ = station;
  holder_seen_ns_ = now_ns;
  has_set_point_ = false;
  stopped_ = false;
  return {true, ""};
}

Decision VehicleControl::release(const std::string& station, std::int64_t now_ns) {
  expire(now_ns);
  if (holder_.empty()) return {false, "nobody holds the pilot role"};
  if (holder_ != station) return {false, "the pilot role is held by '" + holder_ + "', not '" + station + "'"};
  holder_.clear();
  has_set_point_ = false;
  stopped_ = false;
  return {true, ""};
}

Decision VehicleControl::handOver(const std::string& station, const std::string& to, std::int64_t now_ns) {
  expire(now_ns);
  if (holder_ != station || holder_.empty()) {
    return {false, holder_.empty() ? "nobody holds the pilot role"
                                   : "the pilot role is held by '" + holder_ + "', not '" + station + "'"};
  }
  if (to.empty()) return {false, "hand-over names no station"};
  holder_ = to;
  holder_seen_ns_ = now_ns;
  has_set_point_ = false;  // the new pilot starts from zero thrust
  return {true, ""};
}

Decision VehicleControl::setPoint(const std::string& station, const SetPoint& set_point, std::int64_t now_ns) {
  expire(now_ns);
  if (holder_.empty()) return {false, "'" + station + "' does not hold the pilot role (nobody does)"};
  if (holder_ != station) return {false, "the pilot role is held by '" + holder_ + "', not '" + station + "'"};
  if (!inRange(set_point.surge) || !inRange(set_point.sway) || !inRange(set_point.yaw_rate)) {
    return {false, "set-point outside [-1, 1]"};
  }
  holder_seen_ns_ = now_ns;
  set_point_ = set_point;
  set_point_ns_ = now_ns;
  has_set_point_ = true;
  return {true, ""};
}

ControlOutput VehicleControl::output(std::int64_t now_ns) {
  expire(now_ns);
  ControlOutput out;
  out.holder = holder_;
  if (has_set_point_) out.command_age_s = static_cast<double>(now_ns - set_point_ns_) * 1e-9;
  if (holder_.empty()) {
    out.mode = stopped_ ? ControlMode::kFailsafe : ControlMode::kAutonomous;
    return out;
  }
  if (!has_set_point_) {
    out.mode = ControlMode::kPilot;  // taken, no set-point yet: zero thrust
    return out;
  }
  if (now_ns - set_point_ns_ > command_timeout_ns_) {
    out.mode = ControlMode::kFailsafe;
    return out;
  }
  out.mode = ControlMode::kPilot;
  out.thrust = set_point_;
  return out;
}

}  // namespace tankside::net
