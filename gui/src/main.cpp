// The Tankside station.

#include <algorithm>
#include <filesystem>
#include <optional>
#include <iostream>
#include <string>
#include <vector>

#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include "display_check.h"
#include "main_window.h"
#include "map_view.h"
#include "station_parameters.h"
#include "tankside/core/logging/log_parameters.h"
#include "tankside/core/model/input_file.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/params/bundled_presets.h"
#include "tankside/core/params/preset_file.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/version.h"
#include "tankside/net/link_parameters.h"

namespace {

void describeOptions(QCommandLineParser& parser) {
  parser.setApplicationDescription(
      "Tankside operator station. With a mission log (.mcap or .rblog) it replays it through the\n"
      "whole pipeline; with nothing given it shows a simulated tank trial.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addOption({"params", "Load a parameter preset before starting: a YAML file, or a preset shipped with Tankside by name (paper-method, fastslam, small-cameras).", "file"});
  parser.addOption({"set", "Set one parameter, e.g. --set display.grid_spacing_m=0.25.",
                    "key=value"});
  parser.addOption({"settings", "Keep the window layout in this INI file.", "file"});
  parser.addOption({"screenshot", "Save a picture of the window to this PNG file and quit.",
                    "file"});
  parser.addOption({"scenario", "The simulated trial to show when no vehicle is given "
                                "(paper-room, l-tank, pool, cistern, or a scenario file).",
                    "name"});
  parser.addOption({"no-demo", "Start without the simulated trial."});
  parser.addOption({"screenshot-delay", "Wait this long before --screenshot grabs the window.",
                    "ms", "1500"});
  parser.addOption({"connect", "Watch the live vehicle at this endpoint (host:port, e.g. "
                                "127.0.0.1:5600, as 'tankside-cli vehicle' binds it).", "endpoint"});
  parser.addPositionalArgument("log", "A mission log (.mcap) or text log (.rblog) to replay.", "[LOG]");
}

// --help and --version answer without a display.
bool answeredWithoutDisplay(int argc, char** argv, int& exit_code) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h" || a == "--help-all") {
      QCoreApplication app(argc, argv);
      QCoreApplication::setApplicationVersion(tankside::core::kVersion);
      QCommandLineParser parser;
      describeOptions(parser);
      std::cout << parser.helpText().toStdString();
      exit_code = 0;
      return true;
    }
    if (a == "--version" || a == "-v") {
      std::cout << "tankside " << tankside::core::kVersion << "\n";
      exit_code = 0;
      return true;
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  int early_exit = 0;
  if (answeredWithoutDisplay(argc, argv, early_exit)) return early_exit;

  const tankside::gui::DisplayStatus display = tankside::gui::checkDisplay();
  if (!display.available) {
    std::cerr << "tankside: " << display.reason << ".\n" << tankside::gui::noDisplayAdvice() << "\n";
    return 2;
  }

  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("Tankside");
  QCoreApplication::setApplicationName("Tankside station");
  QCoreApplication::setApplicationVersion(tankside::core::kVersion);

  QCommandLineParser parser;
  describeOptions(parser);
  if (!parser.parse(QCoreApplication::arguments())) {
    std::cerr << "tankside: " << parser.errorText().toStdString() << " (see tankside --help)\n";
    return 2;
  }
  if (parser.positionalArguments().size() > 1) {
    std::cerr << "tankside: unexpected argument '"
              << parser.positionalArguments().at(1).toStdString() << "' (see tankside --help)\n";
    return 2;
  }

  auto& logger = tankside::core::processLogger();
  logger.addSink(std::make_shared<tankside::core::StreamLogSink>(std::cerr));

  tankside::core::ParameterRegistry registry;
  tankside::core::defineCoreParameters(registry);
  tankside::gui::defineStationParameters(registry);
  tankside::net::defineLinkParameters(registry);
  try {
    for (const QString& path : parser.values("params")) {
      tankside::core::loadPresetFile(
          registry, tankside::core::resolvePreset(path.toStdString(), tankside::core::bundledPresetDirectories()));
    }
    for (const QString& assignment : parser.values("set")) {
      registry.applyAssignment(assignment.toStdString());
    }
  } catch (const std::exception& e) {
    std::cerr << "tankside: " << e.what() << "\n";
    return 1;
  }
  logger.setMinimumLevel(tankside::core::logLevelFrom(registry));

  // The command line is checked whole before any window opens: a bad value is a message and
  // exit status 2, never a station that starts and quietly ignores it.
  int delay_ms = 0;
  {
    bool number = false;
    const QString text = parser.value("screenshot-delay");
    delay_ms = text.toInt(&number);
    constexpr int kLongestDelayMs = 600000;
    if (!number || delay_ms < 0 || delay_ms > kLongestDelayMs) {
      std::cerr << "tankside: --screenshot-delay '" << tankside::core::excerpt(text.toStdString())
                << "' is not a whole number of milliseconds in [0, " << kLongestDelayMs
                << "] (see tankside --help)\n";
      return 2;
    }
    if (parser.isSet("screenshot-delay") && !parser.isSet("screenshot")) {
      std::cerr << "tankside: --screenshot-delay goes with --screenshot (see tankside --help)\n";
      return 2;
    }
  }
  std::optional<tankside::core::Scenario> scenario;
  const bool log_given = !parser.positionalArguments().isEmpty();
  if (log_given && parser.isSet("connect")) {
    std::cerr << "tankside: --connect and a log to replay exclude each other (see tankside --help)\n";
    return 2;
  }
  if (parser.isSet("connect") && parser.isSet("scenario")) {
    std::cerr << "tankside: --connect and --scenario exclude each other (see tankside --help)\n";
    return 2;
  }
  if (log_given && parser.isSet("scenario")) {
    std::cerr << "tankside: --scenario and a log to replay exclude each other (see tankside --help)\n";
    return 2;
  }
  if (!log_given && !parser.isSet("connect") && !parser.isSet("no-demo")) {
    const QString name = parser.isSet("scenario") ? parser.value("scenario") : QStringLiteral("paper-room");
    try {
      scenario = tankside::core::loadScenarioFile(
          tankside::core::resolveScenario(name.toStdString(), tankside::core::bundledScenarioDirectories()));
    } catch (const std::exception& e) {
      std::cerr << "tankside: --scenario: " << tankside::core::excerpt(e.what(), 300)
                << " (see tankside --help)\n";
      return 2;
    }
  } else if (parser.isSet("scenario")) {
    std::cerr << "tankside: --scenario and --no-demo exclude each other (see tankside --help)\n";
    return 2;
  }

  tankside::gui::MainWindow window(registry, logger, parser.value("settings"));
  window.show();

  if (parser.isSet("connect")) {
    window.connectVehicle(parser.value("connect"));
  } else if (log_given) {
    // A log that cannot be played is said so in the window, which keeps running.
    window.openLog(parser.positionalArguments().front());
  } else if (scenario) {
    try {
      window.startDemo(std::move(*scenario), tankside::core::simOptionsFrom(registry));
    } catch (const std::exception& e) {
      logger.error("sim", std::string("no simulated trial: ") + e.what());
      window.showMessage(QString::fromStdString(std::string("no simulated trial: ") + e.what()));
    }
  }

  const QString screenshot = parser.value("screenshot");
  if (!screenshot.isEmpty()) {
    // Give the window time to lay out and the map one real render before grabbing it.
    QTimer::singleShot(delay_ms, &window, [&window, &screenshot] {
      window.mapView()->grabRendered();
      const bool saved = window.grab().save(screenshot);
      if (!saved) std::cerr << "tankside: cannot write " << screenshot.toStdString() << "\n";
      QCoreApplication::exit(saved ? 0 : 1);
    });
  }
  return app.exec();
}
