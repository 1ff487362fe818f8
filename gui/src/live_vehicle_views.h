#pragma once
// What the station adds for a live vehicle: the link banner above the map, the pilot
// (keyboard and gamepad) with its dock, the link-health panel and the record control, all
// fed by the station controller's vehicle link. Built once with the window; without a link
// they say so.

#include <memory>

#include <QObject>

#include "tankside/core/logging/logger.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/net/link_recorder.h"

class QVBoxLayout;

namespace tankside::gui {

class LinkBanner;
class LinkHealthPanel;
class MainWindow;
class PilotController;
class PilotDock;
class RecordControl;
class StationController;

class LiveVehicleViews : public QObject {
  Q_OBJECT

 public:
  // The banner goes at the top of `centre` (the map's column).
  LiveVehicleViews(MainWindow& window, StationController& station, core::ParameterRegistry& registry,
                   core::Logger& logger, QVBoxLayout* centre);

  LinkBanner* banner() const { return banner_; }
  PilotController* pilot() const { return pilot_; }
  PilotDock* pilotDock() const { return pilot_dock_; }
  LinkHealthPanel* linkHealth() const { return health_; }
  RecordControl* recordControl() const { return record_; }

 private:
  std::shared_ptr<net::LinkRecorder> recorder_;
  LinkBanner* banner_ = nullptr;
  PilotController* pilot_ = nullptr;
  PilotDock* pilot_dock_ = nullptr;
  LinkHealthPanel* health_ = nullptr;
  RecordControl* record_ = nullptr;
};

}  // namespace tankside::gui
