#include "pilot_controller.h"

#include <QAbstractSpinBox>
#include <QApplication>
#include <QGuiApplication>
#include <QKeyEvent>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QTextEdit>
#include <QWidget>
#include <QWindow>

#include "gamepad_input.h"
#include "tankside/net/pilot_parameters.h"

namespace tankside::gui {

namespace {

constexpr int kPollMs = 5;                        // the send rate is kept to within this
constexpr std::int64_t kChangedEveryNs = 100'000'000;  // views refresh at 10 Hz at most

bool isPilotKey(int key) {
  switch (key) {
    case Qt::Key_W: case Qt::Key_S: case Qt::Key_A: case Qt::Key_D: case Qt::Key_Q: case Qt::Key_E:
    case Qt::Key_Up: case Qt::Key_Down: case Qt::Key_Left: case Qt::Key_Right:
    case Qt::Key_Space: case Qt::Key_Escape:
      return true;
    default:
      return false;
  }
}

bool isTextInput(QObject* o) {
  return qobject_cast<QLineEdit*>(o) != nullptr || qobject_cast<QAbstractSpinBox*>(o) != nullptr ||
         qobject_cast<QTextEdit*>(o) != nullptr || qobject_cast<QPlainTextEdit*>(o) != nullptr;
}

}  // namespace

PilotController::PilotController(QWidget* window, core::ParameterRegistry& registry,
                                 std::function<net::VehicleLink*()> link, QObject* parent)
    : QObject(parent), window_(window), registry_(registry), link_(std::move(link)),
      input_(net::pilotInputOptionsFrom(registry)), gamepad_(new GamepadInput(this)) {
  options_revision_ = registry_.revision();
  qApp->installEventFilter(this);
  connect(qApp, &QGuiApplication::applicationStateChanged, this, [this](Qt::ApplicationState state) {
    if (state != Qt::ApplicationActive) {
      input_.focusLost();
      pollAndSend();
    }
  });
  connect(gamepad_, &GamepadInput::axesChanged, this, [this](double surge, double sway, double yaw) {
    input_.setAxes(net::PilotSource::kGamepad, {surge, sway, yaw});
  });
  connect(gamepad_, &GamepadInput::enableChanged, this, [this](bool held) {
    input_.setEnableHeld(net::PilotSource::kGamepad, held);
    pollAndSend();
  });
  connect(gamepad_, &GamepadInput::stopPressed, this, &PilotController::stopNow);
  connect(gamepad_, &GamepadInput::connectedChanged, this, [this](bool connected) {
    if (!connected) {
      input_.gamepadLost();
      pollAndSend();
    }
    emit changed();
  });
  timer_.setTimerType(Qt::PreciseTimer);
  timer_.setInterval(kPollMs);
  connect(&timer_, &QTimer::timeout, this, &PilotController::pollAndSend);
  timer_.start();
}

PilotController::~PilotController() { qApp->removeEventFilter(this); }

void PilotController::takeRole() {
  net::VehicleLink* link = link_();
  if (link == nullptr) {
    role_answer_ = tr("no vehicle link: start the station with --connect HOST:PORT");
    emit changed();
    return;
  }
  pending_role_request_ = link->takePilotRole();
  role_answer_ = tr("asking the vehicle for the pilot role...");
  emit changed();
}

void PilotController::releaseRole() {
  net::VehicleLink* link = link_();
  if (link == nullptr) return;
  input_.stop(net::PilotStop::kRoleLost);
  pollAndSend();  // the zero goes out before the release
  pending_role_request_ = link->releasePilotRole();
  role_answer_ = tr("releasing the pilot role...");
  emit changed();
}

void PilotController::sendSetting(const QString& name, const QString& value) {
  net::VehicleLink* link = link_();
  setting_accepted_.reset();
  if (link == nullptr) {
    setting_answer_ = tr("no vehicle link: settings need a live vehicle");
    emit changed();
    return;
  }
  pending_setting_ = name + " = " + value;
  pending_setting_request_ = link->sendSetting(name.toStdString(), value.toStdString());
  setting_answer_ = tr("%1: asking the vehicle...").arg(pending_setting_);
  emit changed();
}

void PilotController::stopNow() {
  input_.stop(net::PilotStop::kStopKey);
  pollAndSend();
  emit changed();
}

void PilotController::readOptions() {
  const std::uint64_t revision = registry_.revision();
  if (revision == options_revision_) return;
  options_revision_ = revision;
  try {
    input_.setOptions(net::pilotInputOptionsFrom(registry_));
    options_problem_.clear();
  } catch (const std::exception& e) {
    options_problem_ = QString::fromStdString(e.what());  // the previous options stay in force
  }
}

void PilotController::updateKeyboardAxes() {
  auto held = [this](int a, int b) { return keys_held_.count(a) != 0 || keys_held_.count(b) != 0; };
  const double surge = (held(Qt::Key_W, Qt::Key_Up) ? 1.0 : 0.0) - (held(Qt::Key_S, Qt::Key_Down) ? 1.0 : 0.0);
  const double sway = (keys_held_.count(Qt::Key_A) ? 1.0 : 0.0) - (keys_held_.count(Qt::Key_D) ? 1.0 : 0.0);
  const double yaw = (held(Qt::Key_Q, Qt::Key_Left) ? 1.0 : 0.0) - (held(Qt::Key_E, Qt::Key_Right) ? 1.0 : 0.0);
  input_.setAxes(net::PilotSource::kKeyboard, {surge, sway, yaw});
}

bool PilotController::handleKey(QObject* watched, QEvent* event) {
  if (!holds_role_) return false;
  // A key reaches the window's QWindow first (then its focus widget), or a widget directly.
  auto* widget = qobject_cast<QWidget*>(watched);
  auto* qwindow = qobject_cast<QWindow*>(watched);
  const bool ours = (widget != nullptr && widget->window() == window_) ||
                    (qwindow != nullptr && qwindow == window_->windowHandle());
  if (!ours) return false;
  auto* key_event = static_cast<QKeyEvent*>(event);
  const int key = key_event->key();
  if (!isPilotKey(key)) return false;
  QObject* target = widget != nullptr ? static_cast<QObject*>(widget) : QApplication::focusWidget();
  if (target != nullptr && isTextInput(target) && key != Qt::Key_Escape) return false;
  if (event->type() == QEvent::ShortcutOverride) {
    event->accept();  // the pilot's keys win over shortcuts (Space for play/pause)
    return true;
  }
  if (key_event->isAutoRepeat()) return true;
  const bool press = event->type() == QEvent::KeyPress;
  if (key == Qt::Key_Escape) {
    if (press) stopNow();
    return true;
  }
  if (key == Qt::Key_Space) {
    input_.setEnableHeld(net::PilotSource::kKeyboard, press);
  } else {
    if (press) {
      keys_held_.insert(key);
    } else {
      keys_held_.erase(key);
    }
    updateKeyboardAxes();
  }
  pollAndSend();
  return true;
}

bool PilotController::eventFilter(QObject* watched, QEvent* event) {
  switch (event->type()) {
    case QEvent::KeyPress:
    case QEvent::KeyRelease:
    case QEvent::ShortcutOverride:
      if (handleKey(watched, event)) return true;
      break;
    case QEvent::WindowDeactivate:
      if (watched == window_) {
        keys_held_.clear();
        input_.focusLost();
        pollAndSend();
      }
      break;
    default:
      break;
  }
  return QObject::eventFilter(watched, event);
}

void PilotController::pollAndSend() {
  readOptions();
  net::VehicleLink* link = link_();
  const bool held = link != nullptr && link->health().pilot_role_held;
  if (holds_role_ && !held) {
    keys_held_.clear();
    updateKeyboardAxes();
    input_.stop(net::PilotStop::kRoleLost);
  }
  holds_role_ = held;
  if (link != nullptr) {
    while (auto ack = link->popAck()) {
      if (ack->kind == "role" && ack->request_id == pending_role_request_) {
        role_answer_ = ack->accepted ? tr("the vehicle answered: done (%1 ms)").arg(ack->round_trip_ns * 1e-6, 0, 'f', 1)
                                     : tr("refused: %1").arg(QString::fromStdString(ack->reason));
        pending_role_request_ = 0;
      } else if (ack->kind == "setting" && ack->request_id == pending_setting_request_) {
        setting_accepted_ = ack->accepted;
        setting_answer_ = ack->accepted ? tr("%1: applied by the vehicle (round trip %2 ms)")
                                              .arg(pending_setting_)
                                              .arg(ack->round_trip_ns * 1e-6, 0, 'f', 1)
                                        : tr("%1: REFUSED: %2").arg(pending_setting_, QString::fromStdString(ack->reason));
        pending_setting_request_ = 0;
        emit changed();
      }
    }
  }
  const std::int64_t now = net::VehicleLink::nowNs();
  const std::optional<net::PilotSend> send = input_.poll(now);
  if (send && held) {
    link->sendPilotSetPoint(send->set_point);
    last_sent_ = send->set_point;
    ++sent_;
  }
  if (now - last_changed_ns_ >= kChangedEveryNs || (send && send->immediate)) {
    last_changed_ns_ = now;
    emit changed();
  }
}

}  // namespace tankside::gui
