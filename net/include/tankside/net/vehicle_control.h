#pragma once
// Who drives the vehicle, decided on the vehicle (net/PROTOCOL.md, "Pilot role" and
// "Failsafe"). One station at a time holds the pilot role: it takes it when nobody holds it,
// hands it over to a named station or releases it; anyone else's set-points are refused with
// the reason. While the role is held, the thrust is the last set-point as long as one arrived
// within command_timeout_s, and zero otherwise (the failsafe). A holder silent (no request
// of any kind) for role_expiry_s loses the role; the vehicle then stays stopped until a
// station takes the role. Released explicitly, the vehicle goes back to its own control (the
// route of a simulated vehicle; idle thrusters for hardware).
// Not thread-safe: the vehicle's request thread owns it. Times in vehicle-clock nanoseconds.

#include <cstdint>
#include <string>

namespace tankside::net {

struct SetPoint {
  double surge = 0.0;
  double sway = 0.0;
  double yaw_rate = 0.0;
};

enum class ControlMode {
  kAutonomous,  // nobody pilots: the vehicle's own control
  kPilot,       // a holder's set-point is in force
  kFailsafe,    // zero thrust: set-points stopped, or the holder vanished
};

const char* controlModeName(ControlMode mode);

struct ControlOutput {
  ControlMode mode = ControlMode::kAutonomous;
  SetPoint thrust;  // meaningful in kPilot and kFailsafe (zero there)
  std::string holder;
  double command_age_s = -1.0;  // since the last accepted set-point; -1: none since the take
};

struct Decision {
  bool accepted = false;
  std::string reason;  // when refused
};

class VehicleControl {
 public:
  // Throws std::invalid_argument unless both are > 0 and finite.
  VehicleControl(double command_timeout_s, double role_expiry_s);

  // Any request from `station` shows it is alive.
  void noteAlive(const std::string& station, std::int64_t now_ns);
  Decision take(const std::string& station, std::int64_t now_ns);
  Decision release(const std::string& station, std::int64_t now_ns);
  Decision handOver(const std::string& station, const std::string& to, std::int64_t now_ns);
  // Values outside [-1, 1] or not finite are refused, as is anyone but the holder.
  Decision setPoint(const std::string& station, const SetPoint& set_point, std::int64_t now_ns);

  ControlOutput output(std::int64_t now_ns);
  const std::string& holder() const { return holder_; }
  double commandTimeoutS() const { return command_timeout_ns_ * 1e-9; }

 private:
  void expire(std::int64_t now_ns);

  std::int64_t command_timeout_ns_;
  std::int64_t role_expiry_ns_;
  std::string holder_;
  std::int64_t holder_seen_ns_ = 0;
  bool stopped_ = false;  // the holder vanished: stay stopped until someone takes the role
  bool has_set_point_ = false;
  SetPoint set_point_;
  std::int64_t set_point_ns_ = 0;
};

}  // namespace tankside::net
