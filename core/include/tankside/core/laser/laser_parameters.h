#pragma once
// The rangefinder's tunable parameters (`laser.*`), as the station's panel, preset files and
// `--set` name them. Defaults come from LaserRangefinderOptions.

#include "tankside/core/laser/laser_options.h"
#include "tankside/core/params/parameter_registry.h"

namespace tankside::core {

void defineLaserParameters(ParameterRegistry& registry);
// The `laser.*` specs alone, defined once: LaserRangefinderOptions::check() reads its ranges here.
const ParameterRegistry& laserParameterCatalogue();

// Throws std::invalid_argument when the values, each valid alone, do not fit together
// (min_depth_m not below max_depth_m).
LaserRangefinderOptions laserOptionsFrom(const ParameterRegistry& registry);

}  // namespace tankside::core
