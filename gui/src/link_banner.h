#pragma once
// The loud line above the map for a live vehicle: amber while the station waits for the
// vehicle, red as soon as the link is lost (no heartbeat for 1 s: net/PROTOCOL.md), hidden
// while the link is up. Checked 20 times a second, so it appears within 50 ms of the link's
// verdict and goes as soon as the vehicle is heard again.

#include <QLabel>
#include <QTimer>

namespace tankside::gui {

class StationController;

class LinkBanner : public QLabel {
  Q_OBJECT

 public:
  explicit LinkBanner(StationController& station, QWidget* parent = nullptr);

  enum class State { kNone, kWaiting, kConnected, kLost };
  State state() const { return state_; }

 public slots:
  void refresh();

 private:
  StationController& station_;
  QTimer timer_;
  State state_ = State::kNone;
};

}  // namespace tankside::gui
