#pragma once
// Parameters of the dense-scan matcher (`scanmatch.*`); whether the runner uses it is
// `slam.scan_matching` (slam_parameters.h).

#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/scanmatch/scan_matcher.h"

namespace tankside::core {

void defineScanMatchParameters(ParameterRegistry& registry);
// The `scanmatch.*` specs alone, defined once: ScanMatcherOptions::check() reads its ranges here.
const ParameterRegistry& scanMatchParameterCatalogue();
// Throws std::invalid_argument when the values, each valid alone, do not fit together.
ScanMatcherOptions scanMatcherOptionsFrom(const ParameterRegistry& registry);

}  // namespace tankside::core
