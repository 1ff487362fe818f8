#pragma once
// Parameters of the vehicle link (`link.*`), in the same registry as every other setting.

#include "tankside/core/params/parameter_registry.h"

namespace tankside::net {

void defineLinkParameters(core::ParameterRegistry& registry);

struct LinkParameters {
  double command_timeout_s = 0.5;  // the vehicle's failsafe delay
  int jpeg_quality = 85;           // camera frames on the wire
};

LinkParameters linkParametersFrom(const core::ParameterRegistry& registry);

}  // namespace tankside::net
