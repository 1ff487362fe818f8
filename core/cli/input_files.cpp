#include "input_files.h"

namespace tankside::cli {

std::vector<std::filesystem::path> inputFiles(const CommandLine& command_line) {
  std::vector<std::filesystem::path> inputs(command_line.positionals().begin(),
                                            command_line.positionals().end());
  for (const std::string& preset : command_line.values("--params")) inputs.emplace_back(preset);
  if (const auto calib = command_line.value("--calib")) inputs.emplace_back(*calib);
  if (const auto scenario = command_line.value("--scenario")) inputs.emplace_back(*scenario);
  return inputs;
}

}  // namespace tankside::cli
