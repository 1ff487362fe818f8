#pragma once
// The --params and --set options that every algorithm subcommand accepts.

#include <vector>

#include "command_line.h"
#include "tankside/core/params/parameter_registry.h"

namespace tankside::cli {

// Options to add to a subcommand's CommandLine.
std::vector<OptionSpec> parameterOptions();

// Applies every --params file in order, then every --set assignment. Throws
// core::PresetError / core::ParameterError naming the file and line or the parameter.
void applyParameterArguments(const CommandLine& command_line, core::ParameterRegistry& registry);

}  // namespace tankside::cli
