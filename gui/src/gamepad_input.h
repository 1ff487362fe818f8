#pragma once
// The first connected gamepad as pilot input (Qt Gamepad): the left stick is surge (up:
// forward) and sway (left: to the left), the right stick's x the yaw rate (left: turn left),
// R1 or L1 held is the enable (dead-man), B the stop. Built without Qt Gamepad (absent when
// the station was configured), it says so and never connects; the keyboard still pilots.

#include <QObject>
#include <QString>

namespace tankside::gui {

class GamepadInput : public QObject {
  Q_OBJECT

 public:
  explicit GamepadInput(QObject* parent = nullptr);
  ~GamepadInput() override;

  // Whether this station was built with Qt Gamepad.
  static bool supported();
  bool connected() const;
  // "none connected", the pad's name, or why there is no gamepad support.
  QString description() const;

 signals:
  // Each in [-1, 1]: surge + forward, sway + left, yaw + counter-clockwise.
  void axesChanged(double surge, double sway, double yaw_rate);
  void enableChanged(bool held);
  void stopPressed();
  void connectedChanged(bool connected);

 private:
  struct Impl;
  Impl* impl_ = nullptr;
};

}  // namespace tankside::gui
