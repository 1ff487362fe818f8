#include "number_arguments.h"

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

}  // namespace tankside::cli
