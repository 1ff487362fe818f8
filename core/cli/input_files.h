#pragma once
// The files a command reads, so that its outputs can be refused when they are one of them.

#include <filesystem>
#include <vector>

#include "command_line.h"

namespace tankside::cli {

// The positionals and the values of --params, --calib and --scenario (those a command
// declares; the others are simply absent).
std::vector<std::filesystem::path> inputFiles(const CommandLine& command_line);

}  // namespace tankside::cli
