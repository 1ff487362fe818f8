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

// A real-valued option (--duration S, --surge X): the value, or `fallback` when absent.
// Throws UsageError naming the command, the option and the range unless it is a finite
// number in [low, high] (or (low, high] with `low_open`).
double realOption(const CommandLine& command_line, const std::string& command, const std::string& name,
                  double fallback, double low, double high, bool low_open = false);

}  // namespace tankside::cli
