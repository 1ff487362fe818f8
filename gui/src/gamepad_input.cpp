#include "gamepad_input.h"

#if TANKSIDE_HAVE_QT_GAMEPAD
#include <QGamepad>
#include <QGamepadManager>
#endif

namespace tankside::gui {

#if TANKSIDE_HAVE_QT_GAMEPAD

struct GamepadInput::Impl {
  QGamepad* pad = nullptr;
  bool enable_l1 = false;
  bool enable_r1 = false;
};

namespace {

void emitAxes(GamepadInput* self, const QGamepad* pad) {
  // Qt's y axes point down: up on the stick is forward.
  emit self->axesChanged(-pad->axisLeftY(), -pad->axisLeftX(), -pad->axisRightX());
}

}  // namespace

GamepadInput::GamepadInput(QObject* parent) : QObject(parent), impl_(new Impl) {
  QGamepadManager* manager = QGamepadManager::instance();
  auto attach = [this, manager] {
    const QList<int> pads = manager->connectedGamepads();
    if (impl_->pad != nullptr) {
      if (pads.contains(impl_->pad->deviceId())) return;
      delete impl_->pad;
      impl_->pad = nullptr;
      impl_->enable_l1 = impl_->enable_r1 = false;
      emit connectedChanged(false);
    }
    if (pads.isEmpty()) return;
    impl_->pad = new QGamepad(pads.first(), this);
    QGamepad* pad = impl_->pad;
    for (auto signal : {&QGamepad::axisLeftXChanged, &QGamepad::axisLeftYChanged, &QGamepad::axisRightXChanged}) {
      connect(pad, signal, this, [this, pad](double) { emitAxes(this, pad); });
    }
    connect(pad, &QGamepad::buttonL1Changed, this, [this](bool held) {
      impl_->enable_l1 = held;
      emit enableChanged(impl_->enable_l1 || impl_->enable_r1);
    });
    connect(pad, &QGamepad::buttonR1Changed, this, [this](bool held) {
      impl_->enable_r1 = held;
      emit enableChanged(impl_->enable_l1 || impl_->enable_r1);
    });
    connect(pad, &QGamepad::buttonBChanged, this, [this](bool pressed) {
      if (pressed) emit stopPressed();
    });
    connect(pad, &QGamepad::connectedChanged, this, [this](bool now) { emit connectedChanged(now); });
    emit connectedChanged(true);
  };
  connect(manager, &QGamepadManager::connectedGamepadsChanged, this, attach);
  attach();
}

GamepadInput::~GamepadInput() { delete impl_; }

bool GamepadInput::supported() { return true; }

bool GamepadInput::connected() const { return impl_->pad != nullptr && impl_->pad->isConnected(); }

QString GamepadInput::description() const {
  if (!connected()) return tr("no gamepad connected");
  const QString name = impl_->pad->name();
  return name.isEmpty() ? tr("gamepad %1").arg(impl_->pad->deviceId()) : name;
}

#else

struct GamepadInput::Impl {};

GamepadInput::GamepadInput(QObject* parent) : QObject(parent) {}
GamepadInput::~GamepadInput() = default;
bool GamepadInput::supported() { return false; }
bool GamepadInput::connected() const { return false; }
QString GamepadInput::description() const {
  return tr("no gamepad support: Qt Gamepad was absent when this station was built (keyboard only)");
}

#endif

}  // namespace tankside::gui
