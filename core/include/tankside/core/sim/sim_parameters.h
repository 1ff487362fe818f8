#pragma once
// The simulator's parameters (`sim.*`) in the registry, and the options they build.
// Defaults are those of SimOptions{}, so the two cannot drift apart.

#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/sim/sim_options.h"

namespace tankside::core {

void defineSimParameters(ParameterRegistry& registry);

// Reads every `sim.*` parameter. Throws std::invalid_argument when the combination fails
// SimOptions::check() (each value alone is range-checked by the registry).
SimOptions simOptionsFrom(const ParameterRegistry& registry);

}  // namespace tankside::core
