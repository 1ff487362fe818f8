#include "link_banner.h"

#include "station_controller.h"

namespace tankside::gui {

namespace {

constexpr int kRefreshMs = 50;

}  // namespace

LinkBanner::LinkBanner(StationController& station, QWidget* parent) : QLabel(parent), station_(station) {
  setObjectName("link_banner");
  setWordWrap(true);
  setAlignment(Qt::AlignCenter);
  setTextInteractionFlags(Qt::TextSelectableByMouse);
  hide();
  timer_.setInterval(kRefreshMs);
  connect(&timer_, &QTimer::timeout, this, &LinkBanner::refresh);
  connect(&station_, &StationController::vehicleLinkChanged, this, &LinkBanner::refresh);
  timer_.start();
}

void LinkBanner::refresh() {
  const net::VehicleLink* link = station_.vehicleLink();
  if (link == nullptr) {
    state_ = State::kNone;
    hide();
    return;
  }
  const net::LinkHealth h = link->health();
  const QString endpoint = QString::fromStdString(h.endpoint);
  if (h.connected) {
    state_ = State::kConnected;
    hide();
    return;
  }
  if (h.heartbeats == 0) {
    state_ = State::kWaiting;
    setStyleSheet("background: #5a4a14; color: #ffe9a8; padding: 8px; font-size: 13pt;");
    setText(tr("Waiting for the vehicle at %1: nothing heard yet. The station connects as soon as it answers.")
                .arg(endpoint));
  } else {
    state_ = State::kLost;
    setStyleSheet("background: #b01010; color: white; padding: 10px; font-size: 18pt; font-weight: bold;");
    const QString name = QString::fromStdString(h.vehicle_name);
    setText(tr("LINK LOST: nothing from '%1' at %2 for %3 s. Its failsafe stops the vehicle; "
               "the station reconnects by itself.")
                .arg(name, endpoint)
                .arg(h.heartbeat_age_s, 0, 'f', 1));
  }
  show();
}

}  // namespace tankside::gui
