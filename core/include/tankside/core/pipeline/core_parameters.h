#pragma once
// Defines every parameter of the core modules in a registry. The station adds its own
// display parameters on top; the CLI uses exactly these.

#include "tankside/core/params/parameter_registry.h"

namespace tankside::core {

void defineCoreParameters(ParameterRegistry& registry);

}  // namespace tankside::core
