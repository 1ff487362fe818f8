#pragma once
// Whole-number options (--frames N, --seeds K, ...), refused as usage errors when they are
// not a whole number in range.

#include <string>

#include "command_line.h"

namespace tankside::cli {

// The option's value, or `fallback` when it is absent. Throws UsageError naming the command,
// the option and the range.
long wholeNumberOption(const CommandLine& command_line, const std::string& command, const std::string& name,
                       long fallback, long low, long high);

}  // namespace tankside::cli
