#pragma once
// The pilot's view: who holds the pilot role (with Take and Release), whether the enable is
// held or why the command stopped, the set-point sent now, whether the vehicle acknowledged
// it, what the vehicle reports it commands (its telemetry), the gamepad, a STOP button, and
// the vehicle's settings (lasers on or off, forward camera exposure) with the vehicle's answer.

#include <QWidget>

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace tankside::gui {

class PilotController;
class StationController;

class PilotDock : public QWidget {
  Q_OBJECT

 public:
  PilotDock(PilotController& pilot, StationController& station, QWidget* parent = nullptr);

  // The texts shown (tests).
  QString roleText() const;
  QString commandText() const;
  QString ackText() const;
  QString vehicleText() const;
  QString enableText() const;
  QPushButton* takeButton() const { return take_; }
  QPushButton* releaseButton() const { return release_; }
  QPushButton* stopButton() const { return stop_; }
  QCheckBox* lasersBox() const { return lasers_; }
  QDoubleSpinBox* exposureBox() const { return exposure_; }
  QPushButton* exposureButton() const { return exposure_apply_; }
  QString settingText() const;

 public slots:
  void refresh();

 private:
  PilotController& pilot_;
  StationController& station_;
  QLabel* role_ = nullptr;
  QLabel* enable_ = nullptr;
  QLabel* command_ = nullptr;
  QLabel* ack_ = nullptr;
  QLabel* vehicle_ = nullptr;
  QLabel* gamepad_ = nullptr;
  QLabel* answer_ = nullptr;
  QPushButton* take_ = nullptr;
  QPushButton* release_ = nullptr;
  QPushButton* stop_ = nullptr;
  QCheckBox* lasers_ = nullptr;
  QDoubleSpinBox* exposure_ = nullptr;
  QPushButton* exposure_apply_ = nullptr;
  QLabel* setting_ = nullptr;
};

}  // namespace tankside::gui
