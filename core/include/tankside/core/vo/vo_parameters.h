#pragma once
// The visual odometry's parameters (`vo.*`) in the registry, and the options they build.
// Defaults are those of VoOptions{}, so the two cannot drift apart.

#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/vo/vo_options.h"

namespace tankside::core {

void defineVoParameters(ParameterRegistry& registry);
// The `vo.*` specs alone, defined once: VoOptions::check() reads its ranges here.
const ParameterRegistry& voParameterCatalogue();

// Throws std::invalid_argument when the combination fails VoOptions::check().
VoOptions voOptionsFrom(const ParameterRegistry& registry);

}  // namespace tankside::core
