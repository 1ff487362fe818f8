#include "number_arguments.h"

#include <cmath>
#include <cstdio>

#include "tankside/core/model/input_file.h"

namespace tankside::cli {

long wholeNumberOption(const CommandLine& command_line, const std::string& command, const std::string& name,
                       long fallback, long low, long high) {
  const auto text = command_line.value(name);
  if (!text) return fallback;
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text->size() || value < low || value > high) {
    throw UsageError(command + ": " + name + " '" + *text + "' is not a whole number in [" + std::to_string(low) +
                     ", " + std::to_string(high) + "]");
  }
  return value;
}

double realOption(const CommandLine& command_line, const std::string& command, const std::string& name,
                  double fallback, double low, double high, bool low_open) {
  const auto text = command_line.value(name);
  if (!text) return fallback;
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const bool above_low = low_open ? value > low : value >= low;
  if (used == 0 || used != text->size() || !std::isfinite(value) || !above_low || value > high) {
    char range[96];
    std::snprintf(range, sizeof range, "%s%.12g, %.12g]", low_open ? "(" : "[", low, high);
    throw UsageError(command + ": " + name + " '" + core::excerpt(*text) + "' is not a number in " + range);
  }
  return value;
}

}  // namespace tankside::cli
