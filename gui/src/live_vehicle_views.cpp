#include "live_vehicle_views.h"

#include <QDockWidget>
#include <QVBoxLayout>

#include "link_banner.h"
#include "link_health_panel.h"
#include "main_window.h"
#include "pilot_controller.h"
#include "pilot_dock.h"
#include "record_control.h"
#include "station_controller.h"

namespace tankside::gui {

LiveVehicleViews::LiveVehicleViews(MainWindow& window, StationController& station, core::ParameterRegistry& registry,
                                   core::Logger& logger, QVBoxLayout* centre)
    : QObject(&window), recorder_(std::make_shared<net::LinkRecorder>()) {
  station.setLinkTap([recorder = recorder_](const net::WireMessage& m, std::int64_t arrival_ns) {
    recorder->tap(m, arrival_ns);
  });
  banner_ = new LinkBanner(station, &window);
  centre->insertWidget(0, banner_);
  pilot_ = new PilotController(&window, registry, [&station] { return station.vehicleLink(); }, this);
  pilot_dock_ = new PilotDock(*pilot_, station, &window);
  health_ = new LinkHealthPanel(station, &window);
  record_ = new RecordControl(station, recorder_, logger, &window, &window, &registry);
  QDockWidget* pilot = window.addViewDock(tr("Pilot"), "dock_pilot", pilot_dock_, Qt::RightDockWidgetArea, true);
  QDockWidget* record = window.addViewDock(tr("Record"), "dock_record", record_, Qt::BottomDockWidgetArea, true);
  QDockWidget* health = window.addViewDock(tr("Link health"), "dock_link_health", health_, Qt::BottomDockWidgetArea, true);
  // The pilot below the parameters; the recorder and the link's health share the log's place
  // (the window stays narrow enough for a laptop's screen) and the health comes to the front
  // with a link.
  auto* parameters = window.findChild<QDockWidget*>("dock_parameters");
  auto* log = window.findChild<QDockWidget*>("dock_log");
  if (parameters != nullptr) {
    window.splitDockWidget(parameters, pilot, Qt::Vertical);
    window.resizeDocks({parameters, pilot}, {300, 330}, Qt::Vertical);
  }
  if (log != nullptr) {
    window.tabifyDockWidget(log, record);
    window.tabifyDockWidget(log, health);
  }
  connect(&station, &StationController::vehicleLinkChanged, this, [&station, health, log] {
    if (station.vehicleLink() != nullptr) {
      health->raise();
    } else if (log != nullptr) {
      log->raise();
    }
  });
  if (log != nullptr) log->raise();
}

}  // namespace tankside::gui
