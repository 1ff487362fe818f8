#pragma once
// The `fastslam.*` parameters: particle count, resampling rule, random seed, threads, the
// weight of unmatched sightings, association and landmark lifecycle.

#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/slam/fast_slam.h"

namespace tankside::core {

void defineFastSlamParameters(ParameterRegistry& registry);
// Throws ParameterError / std::invalid_argument naming a refused value.
FastSlamOptions fastSlamOptionsFrom(const ParameterRegistry& registry);

}  // namespace tankside::core
