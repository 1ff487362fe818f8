#pragma once
// The station's main window: the map in the centre; camera views, parameters and the log
// in docks that the user arranges. The arrangement and window geometry persist across runs;
// View > Reset layout brings back the original one.

#include <functional>
#include <memory>

#include <QByteArray>
#include <QImage>
#include <QMainWindow>
#include <QString>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/laser/laser_scan.h"
#include "tankside/core/logging/logger.h"
#include "tankside/core/model/snapshot.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/vo/visual_odometry_stage.h"

class QLabel;
class QMenu;
class QSettings;
class QTimer;

namespace tankside::core {
class PipelineWorker;
class TrialPlayer;
}

namespace tankside::gui {

class CameraView;
class GuiThreadRelay;
class LogPanel;
class MapView;
class ParameterPanel;
class PlotPanel;
class ReviewController;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // settings_path: an INI file to keep the layout in; empty for the user's default settings.
  MainWindow(core::ParameterRegistry& registry, core::Logger& logger,
             const QString& settings_path = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  MapView* mapView() const { return map_; }
  ParameterPanel* parameterPanel() const { return parameters_; }
  LogPanel* logPanel() const { return log_; }
  CameraView* forwardCamera() const { return forward_camera_; }
  CameraView* downwardCamera() const { return downward_camera_; }
  PlotPanel* plotPanel() const { return plots_; }
  ReviewController* review() const { return review_; }

  // One view ("map", "forward", "downward", or a plot's key such as "position_error") as an
  // image `width_px` wide at that resolution; a null image for an unknown name.
  QImage renderView(const QString& view, int width_px);
  // Throws std::runtime_error naming the path or the view when it cannot be written.
  void exportViewPng(const QString& view, int width_px, const QString& path);

  void resetLayout();
  void saveLayout();

  // Shows a simulated trial as the vehicle: its cameras, the tank and the true track, and
  // runs the pipeline on it (rangefinder, visual odometry, SLAM) on a worker thread: the
  // laser lines found over the forward picture, the estimate, its ellipses, the landmarks
  // and the particles on the map. The window owns the player and stops it when it closes.
  void startDemo(std::unique_ptr<core::TrialPlayer> player);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void createDocks();
  void createMenus();
  void createStatusBar();
  void restoreLayout();
  void applyDisplayParameters();
  void showStatusProblem(const QString& text);
  void pollDemo();
  void drawPipeline();
  void stopDemo();
  // File > Export and Review > Add bookmark: ask for a file (or a label), report failures.
  void createReviewMenus(QMenu* file);
  void runExport(const QString& what, const QString& filter, const std::function<void(const std::string&)>& write);

  core::ParameterRegistry& registry_;
  core::Logger& logger_;
  std::unique_ptr<QSettings> settings_;
  std::shared_ptr<GuiThreadRelay> relay_;
  int listener_ = 0;
  QByteArray default_state_;
  std::unique_ptr<core::TrialPlayer> demo_;
  std::unique_ptr<core::PipelineWorker> pipeline_;
  core::SnapshotPtr drawn_snapshot_;
  std::shared_ptr<const core::LaserScan> drawn_laser_;
  std::shared_ptr<const core::VoFrameResult> drawn_vo_;
  std::uint64_t pipeline_restarts_seen_ = 0;
  bool pipeline_error_shown_ = false;
  core::CameraModel forward_camera_model_;
  QTimer* demo_timer_ = nullptr;
  int demo_lap_ = 0;
  bool demo_error_shown_ = false;

  MapView* map_ = nullptr;
  ParameterPanel* parameters_ = nullptr;
  LogPanel* log_ = nullptr;
  CameraView* forward_camera_ = nullptr;
  CameraView* downward_camera_ = nullptr;
  PlotPanel* plots_ = nullptr;
  ReviewController* review_ = nullptr;
  QLabel* source_label_ = nullptr;
  QLabel* revision_label_ = nullptr;
  QLabel* problem_label_ = nullptr;
};

}  // namespace tankside::gui
