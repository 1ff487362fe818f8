#include "parameter_arguments.h"

#include "tankside/core/params/bundled_presets.h"
#include "tankside/core/params/preset_file.h"

namespace tankside::cli {

std::vector<OptionSpec> parameterOptions() {
  return {{"--params", true, true}, {"--set", true, true}};
}

void applyParameterArguments(const CommandLine& command_line, core::ParameterRegistry& registry) {
  for (const std::string& path : command_line.values("--params")) {
    core::loadPresetFile(registry, core::resolvePreset(path, core::bundledPresetDirectories()));
  }
  for (const std::string& assignment : command_line.values("--set")) {
    try {
      registry.applyAssignment(assignment);
    } catch (const core::ParameterError& e) {
      throw core::ParameterError(std::string("--set ") + e.what());
    }
  }
}

}  // namespace tankside::cli
