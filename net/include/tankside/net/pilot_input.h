#pragma once
// The pilot's input shaping, between the sticks and keys and the set-points sent to the
// vehicle (net/PROTOCOL.md, "Pilot role and failsafe"). Raw axes in [-1, 1] from the keyboard
// and the gamepad go through a deadband and an expo curve, are scaled by each axis's limit,
// and are only in force while the enable (dead-man) key or button is held. Set-points leave
// at a fixed rate; a stop (the stop key, the window losing focus, the gamepad going away, the
// enable released) gives a zero set-point at once, and after a stop the command stays zero
// until the enable is pressed again. No Qt here: the station maps its keys and gamepad to it.
// Not thread-safe: the station's GUI thread owns it. Times in nanoseconds of any one clock.

#include <cstdint>
#include <optional>
#include <string>

#include "tankside/net/vehicle_control.h"

namespace tankside::net {

struct PilotInputOptions {
  double deadband = 0.08;       // raw magnitude below this is zero; [0, 0.5)
  double expo = 0.3;            // 0: linear, 1: cubic; [0, 1]
  double max_surge = 0.6;       // each axis's limit, a fraction of full thrust; (0, 1]
  double max_sway = 0.5;
  double max_yaw_rate = 0.5;
  double send_rate_hz = 20.0;   // set-points per second while piloting; [2, 50]

  // Throws std::invalid_argument naming the first unusable value.
  void check() const;
};

// One axis: 0 inside the deadband, then rescaled so the output starts at 0 at the deadband's
// edge and reaches +-1 at full deflection, then (1 - expo) u + expo u^3. Input clamped to
// [-1, 1]; not finite gives 0.
double shapeAxis(double raw, double deadband, double expo);

enum class PilotSource { kKeyboard, kGamepad };

enum class PilotStop {
  kNone,
  kStopKey,         // the pilot pressed stop
  kFocusLost,       // the station's window lost the keyboard focus
  kGamepadLost,     // the gamepad disconnected
  kEnableReleased,  // the dead-man was let go
  kRoleLost,        // the station no longer holds the pilot role
};

const char* pilotStopName(PilotStop stop);

struct PilotSend {
  SetPoint set_point;
  bool immediate = false;  // a zero sent at once for a stop, ahead of the rate
};

class PilotInput {
 public:
  explicit PilotInput(PilotInputOptions options = {});

  // Checked (std::invalid_argument); the axes keep their values.
  void setOptions(const PilotInputOptions& options);
  const PilotInputOptions& options() const { return options_; }

  // The raw deflection of one source (keyboard: -1, 0 or 1 per axis; gamepad: its sticks).
  // The sources add up, clamped to [-1, 1] per axis.
  void setAxes(PilotSource source, const SetPoint& raw);
  void setEnableHeld(PilotSource source, bool held);
  // A stop: zero at once, and zero until the enable is pressed afresh.
  void stop(PilotStop reason);
  // The window lost the focus: the keyboard's keys are released (no release event will come)
  // and the command stops.
  void focusLost();
  // The gamepad went away: its axes and enable are released and the command stops.
  void gamepadLost();

  // Enable held, no stop since it was pressed.
  bool active() const;
  bool enableHeld() const { return enable_keyboard_ || enable_gamepad_; }
  PilotStop lastStop() const { return last_stop_; }
  // The set-point in force now (zero unless active).
  SetPoint command() const;

  // What to send at `now_ns`, if anything: the command at the fixed rate, or a zero at once
  // after a stop. The first call sends at once.
  std::optional<PilotSend> poll(std::int64_t now_ns);

 private:
  void requestImmediateZero() { immediate_zero_ = true; }

  PilotInputOptions options_;
  SetPoint keyboard_;
  SetPoint gamepad_;
  bool enable_keyboard_ = false;
  bool enable_gamepad_ = false;
  bool latched_ = false;  // a stop since the enable was last pressed
  PilotStop last_stop_ = PilotStop::kNone;
  bool immediate_zero_ = false;
  bool sent_once_ = false;
  std::int64_t next_send_ns_ = 0;
};

}  // namespace tankside::net
