#pragma once
// Parameters of the logging facility (`log.*`).

#include "tankside/core/logging/logger.h"
#include "tankside/core/params/parameter_registry.h"

namespace tankside::core {

void defineLogParameters(ParameterRegistry& registry);

// The minimum level named by `log.level`.
LogLevel logLevelFrom(const ParameterRegistry& registry);

}  // namespace tankside::core
