#include "cli_app.h"

#include <algorithm>
#include <exception>
#include <ostream>

#include "command_line.h"
#include "subcommands.h"
#include "tankside/core/model/input_file.h"
#include "tankside/core/version.h"

namespace tankside::cli {

namespace {

void printHelp(std::ostream& out) {
  out << "tankside-cli " << core::kVersion
      << " - headless tools of the Tankside station\n\n"
         "usage: tankside-cli <command> [arguments]\n"
         "       tankside-cli --version | --help\n\n"
         "commands:\n";
  for (const Subcommand& c : subcommands()) {
    std::string name = c.name;
    name.resize(std::max<std::size_t>(name.size() + 2, 12), ' ');
    out << "  " << name << c.summary << "\n";
  }
  out << "\n'tankside-cli <command> --help' describes one command.\n"
         "Exit status: 0 success, 1 bad input (reason on stderr), 2 bad usage.\n";
}

}  // namespace

// A path and a reason of under 200 characters.
constexpr std::size_t kLongestReason = 400;

const std::vector<Subcommand>& subcommands() {
  static const std::vector<Subcommand> kCommands = {
      {"params", "list, check and save parameter presets", &runParamsCommand},
      {"info", "describe a mission log: channels, counts, rates, problems", &runInfoCommand},
      {"export", "export a mission log's frames or its sensor data as rblog", &runExportCommand},
      {"recover", "rewrite a mission log that was not closed properly", &runRecoverCommand},
      {"sim", "run a simulated tank trial (events, frames, ground truth)", &runSimCommand},
      {"calibrate", "camera intrinsics and distortion from checkerboard pictures", &runCalibrateCommand},
      {"laser", "distances to the walls from one forward frame's laser lines", &runLaserCommand},
      {"laser-study", "rangefinder accuracy on simulated frames, paper vs refined method", &runLaserStudyCommand},
      {"eval", "Monte-Carlo trials on the simulator, every filter, median and worst metrics", &runEvalCommand},
      {"slam", "localisation and mapping over a log, with accuracy metrics", &runSlamCommand},
      {"report", "a self-contained HTML mission report: map, error plots, metrics, bookmarks", &runReportCommand},
      {"compare", "one log run with two parameter sets (or filters): both metric sets side by side", &runCompareCommand},
      {"vo", "visual odometry between two downward frames", &runVoCommand},
      {"vo-scale", "calibrate the visual odometry's metres per pixel from two frames", &runVoScaleCommand},
      {"deadreckon", "visual odometry + compass over a mission log, with accuracy metrics", &runDeadreckonCommand},
      {"vehicle", "a vehicle on the link: the simulator in real time, or the cameras and compass", &runVehicleCommand},
      {"record", "record a live vehicle link as a mission log", &runRecordCommand},
      {"pilot", "take the pilot role of a vehicle and hold a set-point", &runPilotCommand},
      {"keygen", "write a CURVE key pair for the link (ZeroMQ certificates)", &runKeygenCommand},
  };
  return kCommands;
}

int runCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty()) {
    printHelp(err);
    return kExitUsage;
  }
  const std::string& first = args.front();
  if (first == "--help" || first == "-h" || first == "help") {
    printHelp(out);
    return kExitOk;
  }
  if (first == "--version") {
    out << "tankside-cli " << core::kVersion << "\n";
    return kExitOk;
  }
  for (const Subcommand& c : subcommands()) {
    if (first != c.name) continue;
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    try {
      return c.run(rest, out, err);
    } catch (const UsageError& e) {
      err << "tankside-cli " << core::excerpt(e.what(), kLongestReason) << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      // Whatever built the message, the reason stays one readable line.
      err << "tankside-cli " << c.name << ": " << core::excerpt(e.what(), kLongestReason) << "\n";
      return kExitBadInput;
    }
  }
  err << "tankside-cli: unknown command '" << first << "' (see tankside-cli --help)\n";
  return kExitUsage;
}

}  // namespace tankside::cli
