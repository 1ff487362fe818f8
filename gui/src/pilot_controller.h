#pragma once
// The station's pilot: maps the keyboard and the gamepad to the pilot input
// (net/pilot_input.h) and sends its set-points on the vehicle link at the input's fixed rate
// while this station holds the pilot role.
//
// Keys (only while this station holds the role, anywhere in the station's window except a
// text field): W/S or Up/Down surge, A/D sway, Q/E or Left/Right yaw, Space held is the
// enable (dead-man), Escape the stop. The window losing the focus (another window
// activated, the application deactivated), the gamepad disconnecting, the stop key or the
// enable released send a zero set-point at once.

#include <cstdint>
#include <functional>
#include <optional>
#include <set>

#include <QObject>
#include <QString>
#include <QTimer>

#include "tankside/core/params/parameter_registry.h"
#include "tankside/net/pilot_input.h"
#include "tankside/net/vehicle_link.h"

class QWidget;

namespace tankside::gui {

class GamepadInput;

class PilotController : public QObject {
  Q_OBJECT

 public:
  // `link` gives the current vehicle link (null without one); `window` is the station's
  // window, whose keys and focus are watched.
  PilotController(QWidget* window, core::ParameterRegistry& registry, std::function<net::VehicleLink*()> link,
                  QObject* parent = nullptr);
  ~PilotController() override;

  void takeRole();
  void releaseRole();
  void stopNow();  // the stop key or button
  // Sends a vehicle setting (net/PROTOCOL.md, "Vehicle settings"); the vehicle's answer
  // (applied, or refused and why) comes back in lastSettingAnswer().
  void sendSetting(const QString& name, const QString& value);

  // This station holds the pilot role, as the vehicle last said.
  bool holdsRole() const { return holds_role_; }
  const net::PilotInput& input() const { return input_; }
  std::optional<net::SetPoint> lastSent() const { return last_sent_; }
  std::uint64_t sent() const { return sent_; }
  QString lastRoleAnswer() const { return role_answer_; }
  QString lastSettingAnswer() const { return setting_answer_; }
  // The last setting answered: accepted (true), refused (false), or none / still pending.
  std::optional<bool> lastSettingAccepted() const { return setting_accepted_; }
  const GamepadInput& gamepad() const { return *gamepad_; }
  // Its signals are what a connected pad gives (tests drive them without a pad).
  GamepadInput& gamepad() { return *gamepad_; }
  // Options refused by the input (a preset with bad pilot.* values); empty when in force.
  QString optionsProblem() const { return options_problem_; }

  // Sends now what is due (the timer does it every few milliseconds).
  void pollNow() { pollAndSend(); }

 signals:
  void changed();  // what a pilot view shows has changed (at most ~10 times a second)

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void pollAndSend();
  void updateKeyboardAxes();
  bool handleKey(QObject* watched, QEvent* event);
  void readOptions();

  QWidget* window_;
  core::ParameterRegistry& registry_;
  std::function<net::VehicleLink*()> link_;
  net::PilotInput input_;
  GamepadInput* gamepad_ = nullptr;
  QTimer timer_;
  std::set<int> keys_held_;
  bool holds_role_ = false;
  std::optional<net::SetPoint> last_sent_;
  std::uint64_t sent_ = 0;
  QString role_answer_;
  std::uint64_t pending_role_request_ = 0;
  std::uint64_t pending_setting_request_ = 0;
  QString pending_setting_;  // "name = value" of the request awaited
  QString setting_answer_;
  std::optional<bool> setting_accepted_;
  std::uint64_t options_revision_ = 0;
  QString options_problem_;
  std::int64_t last_changed_ns_ = 0;
};

}  // namespace tankside::gui
