#include "main_window.h"

#include <algorithm>
#include <memory>
#include <optional>

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QScrollArea>
#include <QSettings>
#include <QShowEvent>
#include <QStatusBar>
#include <QTimer>
#include <QUrl>
#include <QVBoxLayout>

#include "camera_view.h"
#include "frozen_laser_view.h"
#include "frozen_vo_view.h"
#include "gui_thread_relay.h"
#include "live_vehicle_views.h"
#include "log_panel.h"
#include "map_view.h"
#include "parameter_panel.h"
#include "plot_panel.h"
#include "responsiveness_probe.h"
#include "comparison_panel.h"
#include "review_controller.h"
#include "station_controller.h"
#include "station_parameters.h"
#include "timeline.h"
#include "tankside/core/version.h"

namespace tankside::gui {

namespace {

constexpr const char* kGeometryKey = "main_window/geometry";
constexpr const char* kStateKey = "main_window/state";
constexpr const char* kRecentKey = "main_window/recent_files";
constexpr int kMaxRecent = 8;
// Bumped whenever the set of docks changes, so an old saved state is not applied to a new
// layout.
constexpr int kLayoutVersion = 8;

bool isPlayableLog(const QString& path) {
  return path.endsWith(".mcap", Qt::CaseInsensitive) || path.endsWith(".rblog", Qt::CaseInsensitive);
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
  setAcceptDrops(true);

  auto* centre = new QWidget(this);
  auto* centre_layout = new QVBoxLayout(centre);
  centre_layout->setContentsMargins(0, 0, 0, 0);
  centre_layout->setSpacing(0);
  message_ = new QLabel(centre);
  message_->setObjectName("message_bar");
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  message_->setStyleSheet("background: #5a3a14; color: #ffe2b0; padding: 6px;");
  message_->hide();
  map_ = new MapView(centre);
  map_->setObjectName("map_view");
  centre_layout->addWidget(message_);
  centre_layout->addWidget(map_, 1);
  setCentralWidget(centre);

  createDocks();
  controller_ = new StationController(registry_, logger_,
                                      StationViews{forward_camera_, downward_camera_, map_, timeline_}, this);
  connect(controller_, &StationController::problem, this, &MainWindow::showMessage);
  connect(controller_, &StationController::refusalsChanged, parameters_, &ParameterPanel::showPipelineRefusals);
  // The timeline and the captions count from the start of what is shown: a log's first stamp,
  // the trial's zero, or a live link's first state (its vehicle stamps with the wall clock).
  auto time_origin = std::make_shared<std::optional<core::Stamp>>();
  connect(controller_, &StationController::sourceChanged, this, [time_origin] { time_origin->reset(); });
  connect(controller_, &StationController::stateDrawn, this, [this, time_origin](const core::StationStatePtr& state) {
    if (time_origin->has_value() || !state) return;
    *time_origin = controller_->description().first_stamp.value_or(
        controller_->history().firstStamp().value_or(state->stamp));
    timeline_->setTimeOrigin(**time_origin);
    forward_camera_->setTimeOrigin(**time_origin);
    downward_camera_->setTimeOrigin(**time_origin);
    frozen_laser_->setTimeOrigin(**time_origin);
  });
  // The pictures drawn now: the state's own, or (a log sought back) those read back from the
  // log for it.
  frozen_laser_->setFrameSource([this]() -> std::optional<std::pair<core::ForwardFrame, core::CameraModel>> {
    const std::shared_ptr<const core::ForwardFrame> frame = controller_->drawnForward();
    if (!frame) return std::nullopt;
    return std::pair{*frame, controller_->forwardCamera()};
  });
  frozen_vo_->setFrameSource([this]() -> std::shared_ptr<const core::DownwardFrame> {
    return controller_->drawnDownward();
  });
  connect(controller_, &StationController::summaryChanged, this, [this](const QString& s) { source_label_->setText(s); });
  live_ = new LiveVehicleViews(*this, *controller_, registry_, logger_, centre_layout);
  plots_ = new PlotPanel(this);
  plots_->setObjectName("plot_panel");
  QDockWidget* plots = addViewDock(tr("Plots"), "dock_plots", plots_, Qt::BottomDockWidgetArea);
  resizeDocks({plots}, {640}, Qt::Horizontal);
  review_ = new ReviewController(registry_, *controller_,
                                 ReviewViews{map_, forward_camera_, downward_camera_, plots_, timeline_}, this);
  connect(review_, &ReviewController::problem, this, &MainWindow::showMessage);
  connect(controller_, &StationController::rerunStarted, review_, &ReviewController::keepEarlierRun);
  compare_ = new ComparisonPanel(registry_, this);
  compare_->setObjectName("comparison_panel");
  QDockWidget* compare = addViewDock(tr("Compare"), "dock_compare", compare_, Qt::RightDockWidgetArea, true);
  // Beside the pilot: a review compares, a live session pilots (each comes to the front with
  // its source).
  if (auto* pilot = findChild<QDockWidget*>("dock_pilot")) {
    tabifyDockWidget(pilot, compare);
    pilot->raise();
  }
  connect(compare_, &ComparisonPanel::resultsChanged, review_,
          [this] { review_->setComparisonTracks(compare_->overlayTracks()); });
  connect(controller_, &StationController::sourceChanged, compare_, [this] {
    const core::SourceDescription& d = controller_->description();
    const bool log = d.kind == "mission_log" || d.kind == "text_log";
    compare_->setLog(log ? QString::fromStdString(d.name) : QString());
  });
  createMenus();
  createStatusBar();
  applyDisplayParameters();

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
  registry_.removeListener(listener_);
  relay_->detach();
}

QString MainWindow::messageText() const { return message_->isVisible() ? message_->text() : QString(); }

void MainWindow::showMessage(const QString& text) {
  message_->setText(text);
  message_->setVisible(!text.isEmpty());
  if (!text.isEmpty()) showStatusProblem(text);
}

bool MainWindow::startDemo(const core::Scenario& scenario, const core::SimOptions& options, double speed) {
  const QString why = controller_->openSimulation(scenario, options, speed);
  if (!why.isEmpty()) {
    logger_.error("sim", why.toStdString());
    showMessage(why);
    return false;
  }
  showMessage({});
  return true;
}

bool MainWindow::connectVehicle(const QString& endpoint) {
  showMessage({});
  const QString why = controller_->openVehicle(endpoint);
  if (!why.isEmpty()) {
    logger_.error("link", why.toStdString());
    showMessage(why);
    return false;
  }
  setWindowTitle(QStringLiteral("Tankside %1 - vehicle at %2").arg(QLatin1String(core::kVersion), endpoint));
  if (auto* pilot = findChild<QDockWidget*>("dock_pilot"); pilot != nullptr && pilot->isVisible()) pilot->raise();
  return true;
}

bool MainWindow::openLog(const QString& path) {
  showMessage({});
  const QString why = controller_->openLog(path);
  if (!why.isEmpty()) {
    logger_.error("log", why.toStdString());
    showMessage(why);
    return false;
  }
  addRecentFile(QFileInfo(path).absoluteFilePath());
  if (auto* compare = findChild<QDockWidget*>("dock_compare"); compare != nullptr && compare->isVisible()) {
    compare->raise();
  }
  setWindowTitle(QStringLiteral("Tankside %1 - %2").arg(QLatin1String(core::kVersion), QFileInfo(path).fileName()));
  return true;
}

QDockWidget* MainWindow::addViewDock(const QString& title, const QString& object_name, QWidget* content,
                                     Qt::DockWidgetArea area, bool scrolled) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(object_name);
  if (scrolled) {
    auto* scroll = new QScrollArea(dock);
    scroll->setObjectName(object_name + "_scroll");
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
    scroll->setWidget(content);
    dock->setWidget(scroll);
  } else {
    dock->setWidget(content);
  }
  dock->setAllowedAreas(Qt::AllDockWidgetAreas);
  addDockWidget(area, dock);
  if (view_menu_ != nullptr) view_menu_->insertAction(view_menu_->actions().value(0), dock->toggleViewAction());
  return dock;
}

void MainWindow::createDocks() {
  forward_camera_ = new CameraView(tr("Forward camera"), this);
  downward_camera_ = new CameraView(tr("Downward camera"), this);
  parameters_ = new ParameterPanel(registry_, this);
  log_ = new LogPanel(logger_, this);
  frozen_laser_ = new FrozenLaserView(registry_, this);
  frozen_vo_ = new FrozenVoView(registry_, this);
  timeline_ = new Timeline(this);
  timeline_->setObjectName("timeline");

  auto* forward = addViewDock(tr("Forward camera"), "dock_forward_camera", forward_camera_, Qt::LeftDockWidgetArea);
  auto* downward = addViewDock(tr("Downward camera"), "dock_downward_camera", downward_camera_, Qt::LeftDockWidgetArea);
  auto* params = addViewDock(tr("Parameters"), "dock_parameters", parameters_, Qt::RightDockWidgetArea);
  auto* timeline = addViewDock(tr("Timeline"), "dock_timeline", timeline_, Qt::BottomDockWidgetArea);
  auto* log = addViewDock(tr("Log"), "dock_log", log_, Qt::BottomDockWidgetArea);
  auto* frozen = addViewDock(tr("Frozen frame"), "dock_frozen_laser", frozen_laser_, Qt::LeftDockWidgetArea);
  tabifyDockWidget(forward, frozen);
  forward->raise();
  auto* frozen_pair = addViewDock(tr("Frozen pair"), "dock_frozen_vo", frozen_vo_, Qt::LeftDockWidgetArea);
  tabifyDockWidget(downward, frozen_pair);
  downward->raise();
  resizeDocks({forward, params}, {440, 360}, Qt::Horizontal);
  resizeDocks({timeline, log}, {80, 140}, Qt::Vertical);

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
  QAction* open = file->addAction(tr("&Open mission log..."), this, &MainWindow::chooseLog);
  open->setShortcut(QKeySequence::Open);
  recent_menu_ = file->addMenu(tr("Open &recent"));
  rebuildRecentMenu();
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);
  review_->addMenus(file, menuBar(), this);

  view_menu_ = menuBar()->addMenu(tr("&View"));
  for (QDockWidget* dock : findChildren<QDockWidget*>()) view_menu_->addAction(dock->toggleViewAction());
  view_menu_->addSeparator();
  QAction* fit = view_menu_->addAction(tr("&Fit map"), map_, &MapView::fitView);
  fit->setShortcut(Qt::Key_F);
  QAction* reset = view_menu_->addAction(tr("&Reset layout"), this, &MainWindow::resetLayout);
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

void MainWindow::chooseLog() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Open mission log"), QString(),
                                                    tr("Mission logs (*.mcap *.rblog);;All files (*)"));
  if (!path.isEmpty()) openLog(path);
}

QStringList MainWindow::recentFiles() const { return settings_->value(kRecentKey).toStringList(); }

void MainWindow::addRecentFile(const QString& path) {
  QStringList recent = recentFiles();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > kMaxRecent) recent.removeLast();
  settings_->setValue(kRecentKey, recent);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recent_menu_->clear();
  const QStringList recent = recentFiles();
  for (const QString& path : recent) {
    recent_menu_->addAction(QFileInfo(path).fileName() + "  (" + QFileInfo(path).absolutePath() + ")", this,
                            [this, path] { openLog(path); });
  }
  recent_menu_->setEnabled(!recent.isEmpty());
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  for (const QUrl& url : event->mimeData()->urls()) {
    if (url.isLocalFile() && isPlayableLog(url.toLocalFile())) {
      event->acceptProposedAction();
      return;
    }
  }
}

void MainWindow::dropEvent(QDropEvent* event) {
  for (const QUrl& url : event->mimeData()->urls()) {
    if (url.isLocalFile()) {
      openLog(url.toLocalFile());
      event->acceptProposedAction();
      return;
    }
  }
}

void MainWindow::createStatusBar() {
  source_label_ = new QLabel(tr("no vehicle connected"), this);
  probe_label_ = new QLabel(this);
  probe_label_->setObjectName("responsiveness");
  revision_label_ = new QLabel(tr("parameters rev %1").arg(registry_.revision()), this);
  problem_label_ = new QLabel(this);
  problem_label_->setStyleSheet("color: #e8b04a");
  statusBar()->addWidget(source_label_);
  statusBar()->addWidget(problem_label_, 1);
  statusBar()->addPermanentWidget(probe_label_);
  statusBar()->addPermanentWidget(revision_label_);
  ResponsivenessProbe* probe = controller_->probe();
  connect(probe, &ResponsivenessProbe::updated, this, [this, probe] {
    probe_label_->setText(tr("GUI stall %1 ms, state age %2 ms")
                              .arg(probe->recentStallMs(), 0, 'f', 0)
                              .arg(probe->recentDrawnAgeMs(), 0, 'f', 0));
  });
}

void MainWindow::showStatusProblem(const QString& text) {
  // The status bar has room for a line: the whole text is in the tooltip (and the log).
  problem_label_->setText(text);
  problem_label_->setToolTip(text);
}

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
  if (state.isEmpty()) return;
  if (restoreState(state, kLayoutVersion)) {
    layout_restored_ = true;
  } else {
    logger_.warning("station", "saved dock layout is from another version; using the default");
  }
}

void MainWindow::applyDefaultProportions() {
  // The parameters tall enough to tune with and the pilot or compare dock below them; along
  // the bottom the timeline, the log's tabs and the plots (which need width for their time
  // axis). Docks are sized only once the window is laid out, so this runs after the first show.
  auto* parameters = findChild<QDockWidget*>("dock_parameters");
  auto* pilot = findChild<QDockWidget*>("dock_pilot");
  if (parameters != nullptr && pilot != nullptr) {
    resizeDocks({parameters, pilot}, {height() * 45 / 100, height() * 47 / 100}, Qt::Vertical);
  }
  auto* forward = findChild<QDockWidget*>("dock_forward_camera");
  if (forward != nullptr && parameters != nullptr) {
    // The pilot's and compare's controls need some 340 px across.
    resizeDocks({forward, parameters}, {width() * 36 / 100, std::max(340, width() * 24 / 100)}, Qt::Horizontal);
  }
  auto* timeline = findChild<QDockWidget*>("dock_timeline");
  auto* log = findChild<QDockWidget*>("dock_log");
  auto* plots = findChild<QDockWidget*>("dock_plots");
  if (timeline != nullptr && log != nullptr && plots != nullptr) {
    resizeDocks({timeline, log, plots}, {width() * 36 / 100, width() * 23 / 100, width() * 41 / 100},
                Qt::Horizontal);
  }
  default_state_ = saveState(kLayoutVersion);
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  if (shown_once_) return;
  shown_once_ = true;
  if (!layout_restored_) QTimer::singleShot(0, this, [this] { applyDefaultProportions(); });
}

void MainWindow::closeEvent(QCloseEvent* event) {
  controller_->closeSource();
  saveLayout();
  event->accept();
}

}  // namespace tankside::gui
