#include "main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>

#include <stdexcept>

#include "camera_view.h"
#include "image_conversion.h"
#include "gui_thread_relay.h"
#include "log_panel.h"
#include "map_view.h"
#include "parameter_panel.h"
#include "plot_panel.h"
#include "plot_view.h"
#include "review_controller.h"
#include "station_parameters.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/sim/trial_player.h"
#include "tankside/core/version.h"

namespace tankside::gui {

namespace {

constexpr const char* kGeometryKey = "main_window/geometry";
constexpr const char* kStateKey = "main_window/state";
// Bumped whenever the set of docks changes, so an old saved state is not applied to a new
// layout.
constexpr int kLayoutVersion = 2;

QDockWidget* makeDock(QMainWindow* window, const QString& title, const QString& object_name,
                      QWidget* content) {
  auto* dock = new QDockWidget(title, window);
  dock->setObjectName(object_name);
  dock->setWidget(content);
  dock->setAllowedAreas(Qt::AllDockWidgetAreas);
  return dock;
}

}  // namespace

MainWindow::MainWindow(core::ParameterRegistry& registry, core::Logger& logger,
                       const QString& settings_path, QWidget* parent)
    : QMainWindow(parent),
      registry_(registry),
      logger_(logger),
      settings_(settings_path.isEmpty()
                    ? std::make_unique<QSettings>()
                    : std::make_unique<QSettings>(settings_path, QSettings::IniFormat)),
      relay_(std::make_shared<GuiThreadRelay>(this)) {
  setWindowTitle(QStringLiteral("Tankside %1").arg(QLatin1String(core::kVersion)));
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowNestedDocks |
                 QMainWindow::AllowTabbedDocks);

  map_ = new MapView(this);
  map_->setObjectName("map_view");
  setCentralWidget(map_);

  createDocks();
  createMenus();
  createStatusBar();
  applyDisplayParameters();
  review_->refreshPlots();  // the plot tabs exist (and say why they are empty) from the start

  std::weak_ptr<GuiThreadRelay> relay = relay_;
  listener_ = registry_.addListener([this, relay](const std::string& name,
                                                  const core::ParameterValue&) {
    if (auto r = relay.lock()) {
      r->post([this, name] {
        revision_label_->setText(tr("parameters rev %1").arg(registry_.revision()));
        if (name.rfind("display.", 0) == 0) applyDisplayParameters();
      });
    }
  });

  resize(1400, 900);
  default_state_ = saveState(kLayoutVersion);
  restoreLayout();
  logger_.info("station", std::string("Tankside ") + core::kVersion + " started");
}

MainWindow::~MainWindow() {
  stopDemo();
  registry_.removeListener(listener_);
  relay_->detach();
}

void MainWindow::stopDemo() {
  // The player feeds the pipeline, so it stops first.
  if (demo_) demo_->stop();
  if (pipeline_) pipeline_->stop();
}

void MainWindow::startDemo(std::unique_ptr<core::TrialPlayer> player) {
  stopDemo();
  demo_ = std::move(player);
  const core::Scenario& scenario = demo_->scenario();
  forward_camera_model_ = demo_->options().forward.camera();
  try {
    pipeline_ = std::make_unique<core::PipelineWorker>(registry_, forward_camera_model_, scenario.start);
    core::PipelineWorker* worker = pipeline_.get();
    demo_->setEventSink([worker](const core::SensorEvent& e) { worker->submit(e); });
    demo_->setLapSink([worker](int, const core::Pose2& start) { worker->restart(start); });
    pipeline_->start();
  } catch (const std::exception& e) {
    pipeline_.reset();
    logger_.error("pipeline", std::string("the pipeline cannot run with these parameters: ") + e.what());
  }
  drawn_snapshot_.reset();
  drawn_laser_.reset();
  drawn_vo_.reset();
  pipeline_restarts_seen_ = 0;
  pipeline_error_shown_ = false;
  map_->clearEstimate();
  std::vector<std::vector<Eigen::Vector2d>> polygons = {scenario.walls_m};
  polygons.insert(polygons.end(), scenario.pillars_m.begin(), scenario.pillars_m.end());
  map_->setTank(polygons);
  map_->clearTrack();
  review_->reset();
  review_->setSource("simulated trial '" + scenario.name + "'");
  review_->setOutline(polygons);
  demo_lap_ = 0;
  demo_error_shown_ = false;
  if (demo_timer_ == nullptr) {
    demo_timer_ = new QTimer(this);
    demo_timer_->setInterval(33);  // about 30 Hz: the cameras' rate
    connect(demo_timer_, &QTimer::timeout, this, &MainWindow::pollDemo);
  }
  demo_->start();
  demo_timer_->start();
  logger_.info("station", "simulated trial '" + scenario.name + "' started (no vehicle given)");
}

void MainWindow::pollDemo() {
  if (!demo_) return;
  core::TrialView view = demo_->take();
  if (!view.error.empty()) {
    if (!demo_error_shown_) {
      logger_.error("sim", "simulated trial stopped: " + view.error);
      demo_error_shown_ = true;
    }
    source_label_->setText(tr("simulated trial stopped"));
    return;
  }
  if (view.lap != demo_lap_) {
    demo_lap_ = view.lap;
    map_->clearTrack();
    map_->clearEstimate();
    review_->reset();
    logger_.info("sim", "trial finished; starting lap " + std::to_string(view.lap + 1));
  }
  if (view.forward) forward_camera_->setFrame(toQImage(view.forward->image_bgr), view.forward->header.capture);
  if (view.downward) downward_camera_->setFrame(toQImage(view.downward->image), view.downward->header.capture);
  if (view.truth) map_->setVehiclePose(*view.truth);
  map_->appendTrack(view.new_track_m);
  drawPipeline();
  source_label_->setText(tr("simulated trial '%1', t = %2 s, lap %3, %4 frames dropped")
                             .arg(QString::fromStdString(demo_->scenario().name))
                             .arg(view.sim_time_s, 0, 'f', 1)
                             .arg(view.lap + 1)
                             .arg(view.dropped_frames));
}

void MainWindow::drawPipeline() {
  if (!pipeline_) return;
  const core::PipelineOutput out = pipeline_->latest();
  if (!out.error.empty()) {
    if (!pipeline_error_shown_) {
      logger_.error("pipeline", "the pipeline stopped: " + out.error);
      pipeline_error_shown_ = true;
    }
    return;
  }
  if (out.restarts != pipeline_restarts_seen_) {
    pipeline_restarts_seen_ = out.restarts;
    map_->clearEstimate();
    review_->reset();
  }
  if (out.snapshot && out.snapshot != drawn_snapshot_) {
    drawn_snapshot_ = out.snapshot;
    map_->setEstimate(*out.snapshot);
    const core::LaserScan* new_laser = out.laser != drawn_laser_ ? out.laser.get() : nullptr;
    const core::VoFrameResult* new_vo = out.vo != drawn_vo_ ? out.vo.get() : nullptr;
    drawn_vo_ = out.vo;
    review_->showState(out.snapshot, new_laser, new_vo);
    review_->setCursorTime(out.snapshot->stamp.seconds());
  }
  if (out.laser && out.laser != drawn_laser_) {
    drawn_laser_ = out.laser;
    // Each segment's two lines where the rangefinder found them (undistorted rows at the
    // segment's centre column), moved back into the distorted picture the view shows: green
    // for a reading, amber where the segment was refused.
    std::vector<OverlayMark> marks;
    for (const core::LaserSegment& s : out.laser->segments) {
      if (s.separation_px <= 0.0) continue;
      const QColor colour = s.valid() ? QColor(90, 255, 120) : QColor(255, 180, 60);
      for (double row : {s.upper_row_px, s.lower_row_px}) {
        const Eigen::Vector2d pixel = forward_camera_model_.distortPoint(
            forward_camera_model_.idealPixelToNormalised({s.centre_column_px, row}));
        marks.push_back({QPointF(pixel.x(), pixel.y()), 8.0, colour});
      }
    }
    forward_camera_->setOverlay(std::move(marks));
  }
}

void MainWindow::createDocks() {
  forward_camera_ = new CameraView(tr("Forward camera"), this);
  downward_camera_ = new CameraView(tr("Downward camera"), this);
  parameters_ = new ParameterPanel(registry_, this);
  log_ = new LogPanel(logger_, this);
  plots_ = new PlotPanel(this);
  plots_->setObjectName("plot_panel");
  review_ = new ReviewController(registry_, map_, plots_, downward_camera_, this);

  auto* forward = makeDock(this, tr("Forward camera"), "dock_forward_camera", forward_camera_);
  auto* downward = makeDock(this, tr("Downward camera"), "dock_downward_camera", downward_camera_);
  auto* params = makeDock(this, tr("Parameters"), "dock_parameters", parameters_);
  auto* log = makeDock(this, tr("Log"), "dock_log", log_);
  auto* plots = makeDock(this, tr("Plots"), "dock_plots", plots_);

  addDockWidget(Qt::LeftDockWidgetArea, forward);
  addDockWidget(Qt::LeftDockWidgetArea, downward);
  addDockWidget(Qt::RightDockWidgetArea, params);
  addDockWidget(Qt::BottomDockWidgetArea, plots);
  addDockWidget(Qt::BottomDockWidgetArea, log);
  resizeDocks({forward, params}, {440, 360}, Qt::Horizontal);
  resizeDocks({plots, log}, {560, 240}, Qt::Horizontal);
  resizeDocks({plots}, {260}, Qt::Vertical);

  connect(parameters_, &ParameterPanel::parameterRefused, this, [this](const QString& reason) {
    logger_.warning("params", reason.toStdString());
    showStatusProblem(reason);
  });
  connect(parameters_, &ParameterPanel::parameterApplied, this,
          [this](const QString& name, const QString& value) {
            logger_.info("params", (name + " = " + value).toStdString());
          });
  connect(log_, &LogPanel::problemLogged, this, &MainWindow::showStatusProblem);
}

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  createReviewMenus(file);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  for (QDockWidget* dock : findChildren<QDockWidget*>()) view->addAction(dock->toggleViewAction());
  view->addSeparator();
  QAction* fit = view->addAction(tr("&Fit map"), map_, &MapView::fitView);
  fit->setShortcut(Qt::Key_F);
  QAction* reset = view->addAction(tr("&Reset layout"), this, &MainWindow::resetLayout);
  reset->setObjectName("action_reset_layout");

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About Tankside"), this, [this] {
    QMessageBox::about(this, tr("About Tankside"),
                       tr("<b>Tankside %1</b><p>Operator station for small underwater vehicles "
                          "that see with light: laser-line rangefinder, downward visual "
                          "odometry and compass, with EKF SLAM and FastSLAM.</p>")
                           .arg(QLatin1String(core::kVersion)));
  });
}

void MainWindow::createReviewMenus(QMenu* file) {
  QMenu* exports = file->addMenu(tr("&Export"));
  exports->addAction(tr("&Trajectory CSV..."), this, [this] {
    runExport(tr("trajectory"), tr("CSV (*.csv)"), [this](const std::string& p) { review_->exportTrajectoryCsv(p); });
  });
  exports->addAction(tr("&Map CSV..."), this, [this] {
    runExport(tr("map"), tr("CSV (*.csv)"), [this](const std::string& p) { review_->exportMapCsv(p); });
  });
  exports->addAction(tr("&Plot data CSV (visible range)..."), this, [this] {
    runExport(tr("plot data"), tr("CSV (*.csv)"), [this](const std::string& p) { review_->exportPlotCsv(p); });
  });
  exports->addAction(tr("View as &PNG..."), this, [this] {
    QStringList views = {"map", "forward", "downward"};
    for (const char* key : {"position_error", "heading_error", "nees", "laser_range", "vo_score"}) views << key;
    bool ok = false;
    const QString view = QInputDialog::getItem(this, tr("Export view"), tr("View:"), views, 0, false, &ok);
    if (!ok) return;
    const int width = QInputDialog::getInt(this, tr("Export view"), tr("Width in pixels:"), 1920, 64, 16384, 1, &ok);
    if (!ok) return;
    runExport(tr("view"), tr("PNG image (*.png)"),
              [this, view, width](const std::string& p) { exportViewPng(view, width, QString::fromStdString(p)); });
  });
  QAction* report = exports->addAction(tr("Mission &report (HTML)..."), this, [this] {
    runExport(tr("report"), tr("HTML (*.html)"), [this](const std::string& p) { review_->exportReport(p); });
  });
  report->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+R")));

  QMenu* review = menuBar()->addMenu(tr("&Review"));
  QAction* bookmark = review->addAction(tr("Add &bookmark..."), this, [this] {
    const double t_s = review_->lastState() ? review_->lastState()->stamp.seconds() : 0.0;
    bool ok = false;
    const QString label = QInputDialog::getText(this, tr("Bookmark"), tr("Label at t = %1 s:").arg(t_s, 0, 'f', 2),
                                                QLineEdit::Normal, QString(), &ok);
    if (!ok) return;
    const QString note = QInputDialog::getMultiLineText(this, tr("Bookmark"), tr("Note (optional):"), QString(), &ok);
    try {
      review_->addBookmark({t_s, label.toStdString(), ok ? note.toStdString() : std::string()});
      logger_.info("review", "bookmark '" + label.toStdString() + "' at " + std::to_string(t_s) + " s" +
                                 (review_->bookmarkPath().empty() ? " (no log open: kept until the station closes)"
                                                                  : " saved to " + review_->bookmarkPath()));
    } catch (const std::exception& e) {
      logger_.error("review", std::string("bookmark kept but not saved: ") + e.what());
    }
  });
  bookmark->setShortcut(QKeySequence(QStringLiteral("Ctrl+B")));
}

void MainWindow::runExport(const QString& what, const QString& filter,
                           const std::function<void(const std::string&)>& write) {
  const QString path = QFileDialog::getSaveFileName(this, tr("Export %1").arg(what), QString(), filter);
  if (path.isEmpty()) return;
  try {
    write(path.toStdString());
    logger_.info("export", what.toStdString() + " written to " + path.toStdString());
  } catch (const std::exception& e) {
    logger_.error("export", what.toStdString() + " not written: " + e.what());
    QMessageBox::warning(this, tr("Export %1").arg(what), QString::fromStdString(e.what()));
  }
}

QImage MainWindow::renderView(const QString& view, int width_px) {
  if (view == "map") return map_->renderImage(width_px);
  if (view == "forward") return forward_camera_->renderImage(width_px);
  if (view == "downward") return downward_camera_->renderImage(width_px);
  if (PlotView* plot = plots_->view(view.toStdString())) return plot->renderImage(width_px);
  return {};
}

void MainWindow::exportViewPng(const QString& view, int width_px, const QString& path) {
  const QImage image = renderView(view, width_px);
  if (image.isNull()) throw std::runtime_error("no view named '" + view.toStdString() + "'");
  if (!image.save(path, "PNG")) throw std::runtime_error("cannot write " + path.toStdString());
}

void MainWindow::createStatusBar() {
  source_label_ = new QLabel(tr("no vehicle connected"), this);
  revision_label_ = new QLabel(tr("parameters rev %1").arg(registry_.revision()), this);
  problem_label_ = new QLabel(this);
  problem_label_->setStyleSheet("color: #e8b04a");
  statusBar()->addWidget(source_label_);
  statusBar()->addWidget(problem_label_, 1);
  statusBar()->addPermanentWidget(revision_label_);
}

void MainWindow::showStatusProblem(const QString& text) { problem_label_->setText(text); }

void MainWindow::applyDisplayParameters() { map_->setDisplayOptions(mapDisplayOptionsFrom(registry_)); }

void MainWindow::resetLayout() {
  restoreState(default_state_, kLayoutVersion);
  for (QDockWidget* dock : findChildren<QDockWidget*>()) dock->show();
}

void MainWindow::saveLayout() {
  settings_->setValue(kGeometryKey, saveGeometry());
  settings_->setValue(kStateKey, saveState(kLayoutVersion));
  settings_->sync();
}

void MainWindow::restoreLayout() {
  const QByteArray geometry = settings_->value(kGeometryKey).toByteArray();
  const QByteArray state = settings_->value(kStateKey).toByteArray();
  if (!geometry.isEmpty() && !restoreGeometry(geometry)) {
    logger_.warning("station", "saved window geometry could not be used; using the default");
  }
  if (!state.isEmpty() && !restoreState(state, kLayoutVersion)) {
    logger_.warning("station", "saved dock layout is from another version; using the default");
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  stopDemo();
  saveLayout();
  event->accept();
}

}  // namespace tankside::gui
