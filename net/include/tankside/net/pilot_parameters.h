#pragma once
// Parameters of the station's pilot input (`pilot.*`): the limits, deadband, expo and send
// rate of net/pilot_input.h, in the same registry as every other setting.

#include "tankside/core/params/parameter_registry.h"
#include "tankside/net/pilot_input.h"

namespace tankside::net {

void definePilotParameters(core::ParameterRegistry& registry);

PilotInputOptions pilotInputOptionsFrom(const core::ParameterRegistry& registry);

}  // namespace tankside::net
