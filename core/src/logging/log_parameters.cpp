#include "tankside/core/logging/log_parameters.h"

namespace tankside::core {

void defineLogParameters(ParameterRegistry& registry) {
  registry.define(ParameterSpec::choice("log.level", "info", {"debug", "info", "warning", "error"},
                                        "least severe log record that is shown"));
  registry.define(ParameterSpec::real("log.repeat_interval_s", 2.0, "s", 0.0, 3600.0,
                                      "a repeated per-frame warning is shown at most this often"));
}

LogLevel logLevelFrom(const ParameterRegistry& registry) {
  const std::string level = registry.text("log.level");
  if (level == "debug") return LogLevel::kDebug;
  if (level == "warning") return LogLevel::kWarning;
  if (level == "error") return LogLevel::kError;
  return LogLevel::kInfo;
}

}  // namespace tankside::core
