#pragma once
// The station's main window: layout and menus only. The map in the centre; camera views,
// parameters, the log and the timeline in docks that the user arranges (the arrangement and
// window geometry persist across runs; View > Reset layout brings back the original one).
// What is shown comes from the station controller (station_controller.h), which owns the
// source, the pipeline and the history; a message bar above the map says what went wrong
// with a log or a setting while the station keeps running.
//
// More views are added as docks: addViewDock() puts one in the View menu and the layout.

#include <memory>

#include <QByteArray>
#include <QMainWindow>
#include <QString>
#include <QStringList>

#include "tankside/core/logging/logger.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/sim/scenario.h"
#include "tankside/core/sim/sim_options.h"

class QDockWidget;
class QLabel;
class QMenu;
class QSettings;

namespace tankside::gui {

class CameraView;
class ComparisonPanel;
class FrozenLaserView;
class FrozenVoView;
class GuiThreadRelay;
class LiveVehicleViews;
class LogPanel;
class MapView;
class ParameterPanel;
class PlotPanel;
class ReviewController;
class StationController;
class Timeline;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // settings_path: an INI file to keep the layout and recent files in; empty for the user's
  // default settings.
  MainWindow(core::ParameterRegistry& registry, core::Logger& logger,
             const QString& settings_path = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  MapView* mapView() const { return map_; }
  ParameterPanel* parameterPanel() const { return parameters_; }
  LogPanel* logPanel() const { return log_; }
  FrozenLaserView* frozenLaserView() const { return frozen_laser_; }
  FrozenVoView* frozenVoView() const { return frozen_vo_; }
  CameraView* forwardCamera() const { return forward_camera_; }
  CameraView* downwardCamera() const { return downward_camera_; }
  Timeline* timeline() const { return timeline_; }
  StationController* controller() const { return controller_; }
  LiveVehicleViews* liveViews() const { return live_; }
  PlotPanel* plotPanel() const { return plots_; }
  ReviewController* review() const { return review_; }
  ComparisonPanel* comparisonPanel() const { return compare_; }
  QString messageText() const;
  QStringList recentFiles() const;

  void resetLayout();
  void saveLayout();

  // The demo: a simulated trial played as the vehicle, through the whole pipeline.
  bool startDemo(const core::Scenario& scenario, const core::SimOptions& options, double speed = 1.0);
  // A mission log (.mcap) or text log (.rblog); a file that cannot be played leaves what runs
  // now running and says why in the message bar.
  bool openLog(const QString& path);
  // The live vehicle at `endpoint` (host:port); a bad endpoint is said in the message bar.
  bool connectVehicle(const QString& endpoint);
  void showMessage(const QString& text);

  // `scrolled`: a panel of controls and text (pilot, record, link health, compare) is put in a
  // scroll area, so that a small dock scrolls instead of clipping it; views that draw to their
  // size (cameras, map, plots) are not.
  QDockWidget* addViewDock(const QString& title, const QString& object_name, QWidget* content,
                           Qt::DockWidgetArea area, bool scrolled = false);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void createDocks();
  void createMenus();
  void createStatusBar();
  void restoreLayout();
  void applyDefaultProportions();
  void applyDisplayParameters();
  void showStatusProblem(const QString& text);
  void addRecentFile(const QString& path);
  void rebuildRecentMenu();
  void chooseLog();

  core::ParameterRegistry& registry_;
  core::Logger& logger_;
  std::unique_ptr<QSettings> settings_;
  std::shared_ptr<GuiThreadRelay> relay_;
  int listener_ = 0;
  QByteArray default_state_;
  bool layout_restored_ = false;  // from the settings, as the user left it
  bool shown_once_ = false;

  MapView* map_ = nullptr;
  QLabel* message_ = nullptr;
  ParameterPanel* parameters_ = nullptr;
  LogPanel* log_ = nullptr;
  FrozenLaserView* frozen_laser_ = nullptr;
  FrozenVoView* frozen_vo_ = nullptr;
  CameraView* forward_camera_ = nullptr;
  CameraView* downward_camera_ = nullptr;
  Timeline* timeline_ = nullptr;
  StationController* controller_ = nullptr;
  LiveVehicleViews* live_ = nullptr;
  PlotPanel* plots_ = nullptr;
  ReviewController* review_ = nullptr;
  ComparisonPanel* compare_ = nullptr;
  QMenu* view_menu_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QLabel* source_label_ = nullptr;
  QLabel* probe_label_ = nullptr;
  QLabel* revision_label_ = nullptr;
  QLabel* problem_label_ = nullptr;
};

}  // namespace tankside::gui
