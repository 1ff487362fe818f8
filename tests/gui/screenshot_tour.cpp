// The README's screenshots of the views that need the window driven (packaging/screenshots.sh
// runs it under a virtual display):
//   station_screenshot_tour MISSION.mcap OUT_DIR
// opens the log, lets its whole-log run finish, puts the cursor at 60 % of the log, and saves
//   station-frozen-frame.png  the Frozen frame dock: the forward picture at the cursor frozen,
//                             the seed paper's method (laser.method paper) with its layers;
//   station-frozen-pair.png   the Frozen pair dock: the downward pair at the cursor;
//   station-compare.png       the window after the Compare dock ran EKF against FastSLAM, the
//                             position-error plot in front.
//   station_screenshot_tour --end MISSION.mcap OUT_DIR
// instead opens the log, lets its whole-log run finish and saves the window at the log's end
// as station-loop-closure.png (a paper-room trial: the dead-reckoning track against the
// filter's after the first corner was seen again), the position-error plot in front.
// Exit status 0 when all were written, 1 (with the reason) otherwise.

#include <chrono>
#include <functional>
#include <iostream>
#include <string>
#include <thread>

#include <QApplication>
#include <QDockWidget>
#include <QDir>
#include <QPushButton>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

#include "comparison_panel.h"
#include "frozen_laser_view.h"
#include "frozen_vo_view.h"
#include "main_window.h"
#include "plot_panel.h"
#include "review_controller.h"
#include "station_controller.h"
#include "station_parameters.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/net/link_parameters.h"

namespace {

using tankside::gui::MainWindow;

bool waitUntil(const std::function<bool()>& done, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void settle(int ms) { waitUntil([] { return false; }, ms); }

bool save(QWidget& widget, const QDir& out, const QString& name) {
  const QString path = out.filePath(name);
  if (!widget.grab().save(path)) {
    std::cerr << "station_screenshot_tour: cannot write " << path.toStdString() << "\n";
    return false;
  }
  std::cout << path.toStdString() << "\n";
  return true;
}

QDockWidget* raiseDock(MainWindow& window, const char* name) {
  auto* dock = window.findChild<QDockWidget*>(name);
  if (dock != nullptr) {
    dock->show();
    dock->raise();
  }
  return dock;
}

}  // namespace

int main(int argc, char** argv) {
  const bool at_end = argc == 4 && std::string(argv[1]) == "--end";
  if (argc != 3 && !at_end) {
    std::cerr << "usage: station_screenshot_tour [--end] MISSION.mcap OUT_DIR\n";
    return 1;
  }
  const char* mission = argv[at_end ? 2 : 1];
  const char* out_dir = argv[at_end ? 3 : 2];
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  const QDir out(QString::fromLocal8Bit(out_dir));
  tankside::core::Logger logger;
  tankside::core::ParameterRegistry registry;
  tankside::core::defineCoreParameters(registry);
  tankside::gui::defineStationParameters(registry);
  tankside::net::defineLinkParameters(registry);
  MainWindow window(registry, logger, out.filePath("tour-layout.ini"));
  window.show();
  if (!window.openLog(QString::fromLocal8Bit(mission))) {
    std::cerr << "station_screenshot_tour: " << window.messageText().toStdString() << "\n";
    return 1;
  }
  tankside::gui::StationController& station = *window.controller();
  if (!waitUntil([&] { return station.history().size() > 10 && !station.worker()->runProgress().running; }, 1800000)) {
    std::cerr << "station_screenshot_tour: the whole-log run did not finish\n";
    return 1;
  }
  const auto& d = station.description();
  const auto first = d.first_stamp.value_or(tankside::core::Stamp());
  const auto last = d.last_stamp.value_or(first);
  station.setPaused(true);
  if (at_end) {
    station.scrub(last);
    window.plotPanel()->showPlot("position_error");
    window.review()->refreshPlots();
    station.tickNow();
    settle(1500);
    return save(window, out, "station-loop-closure.png") ? 0 : 1;
  }
  station.scrub(first + static_cast<std::int64_t>(0.6 * static_cast<double>(last - first)));
  station.tickNow();
  // The pictures of a state sought back are read back from the log.
  waitUntil(
      [&] {
        station.tickNow();
        const auto shown = station.shownState();
        return shown && shown->forward_stamp && station.drawnForward() != nullptr &&
               station.drawnForward()->header.capture == *shown->forward_stamp && station.drawnDownward() != nullptr;
      },
      10000);
  settle(500);

  registry.setFromText("laser.method", "paper");
  QDockWidget* frozen = raiseDock(window, "dock_frozen_laser");
  if (auto* freeze = window.findChild<QPushButton*>("freeze_forward")) freeze->click();
  if (frozen == nullptr || !waitUntil([&] { return window.frozenLaserView()->isFrozen() &&
                                                   window.frozenLaserView()->runs() > 0; }, 10000)) {
    std::cerr << "station_screenshot_tour: the forward frame could not be frozen\n";
    return 1;
  }
  settle(500);
  if (!save(*frozen, out, "station-frozen-frame.png")) return 1;

  QDockWidget* pair = raiseDock(window, "dock_frozen_vo");
  if (auto* freeze = window.findChild<QPushButton*>("freeze_downward")) freeze->click();
  // A pair needs the next downward frame: the replay steps on to it.
  station.stepFrame();
  if (pair == nullptr || !waitUntil([&] { return window.frozenVoView()->isFrozen(); }, 20000)) {
    std::cerr << "station_screenshot_tour: the downward pair could not be frozen\n";
    return 1;
  }
  settle(500);
  if (!save(*pair, out, "station-frozen-pair.png")) return 1;

  tankside::gui::ComparisonPanel& compare = *window.comparisonPanel();
  compare.choose(0, tankside::gui::ComparisonPanel::kInForce, "ekf");
  compare.choose(1, tankside::gui::ComparisonPanel::kInForce, "fastslam");
  if (!compare.run() || !waitUntil([&] { return !compare.running(); }, 600000) || compare.results().size() != 2) {
    std::cerr << "station_screenshot_tour: the comparison did not run: " << compare.statusText().toStdString() << "\n";
    return 1;
  }
  // Room for the whole table, as a reviewer would drag it.
  if (QDockWidget* compare_dock = raiseDock(window, "dock_compare")) {
    if (auto* parameters = window.findChild<QDockWidget*>("dock_parameters")) {
      window.resizeDocks({parameters, compare_dock}, {150, 600}, Qt::Vertical);
    }
  }
  window.plotPanel()->showPlot("position_error");
  window.review()->refreshPlots();
  station.tickNow();
  settle(1500);
  return save(window, out, "station-compare.png") ? 0 : 1;
}
