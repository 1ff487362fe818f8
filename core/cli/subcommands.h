#pragma once
// The tankside-cli subcommands. Each takes the arguments after its name and follows the
// command-line contract in README.md: JSON on stdout, a one-line reason on stderr, exit 0/1/2.

#include <iosfwd>
#include <string>
#include <vector>

namespace tankside::cli {

using SubcommandFunction = int (*)(const std::vector<std::string>& args, std::ostream& out,
                                   std::ostream& err);

struct Subcommand {
  const char* name;
  const char* summary;
  SubcommandFunction run;
};

int runParamsCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runInfoCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runExportCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runRecoverCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runSimCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runCalibrateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runLaserCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runLaserStudyCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runEvalCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runSlamCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runCompareCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runVoCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runVoScaleCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runReportCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runDeadreckonCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runVehicleCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runRecordCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runPilotCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int runKeygenCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Every subcommand, in the order `tankside-cli --help` lists them.
const std::vector<Subcommand>& subcommands();

}  // namespace tankside::cli
