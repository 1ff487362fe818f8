#pragma once
// Parameters of the features step (`features.*`).
//
// The rangefinder and a dense laser scanner need different numbers, so each tunable value
// exists once per profile: `features.rangefinder.inlier_distance_m` and
// `features.dense.inlier_distance_m`, and `features.profile` picks the set in force. Keeping
// both sets (rather than one set that a profile switch overwrites) means a preset file or
// `--set` never loses a value because of the order in which it was applied.
// `features.random_seed` is shared.

#include "tankside/core/features/feature_extractor.h"
#include "tankside/core/params/parameter_registry.h"

namespace tankside::core {

void defineFeatureParameters(ParameterRegistry& registry);

// The options of the profile named by `features.profile`. Throws std::invalid_argument when
// the values, each valid alone, do not fit together (an inlier distance above the
// neighbourhood).
FeatureOptions featureOptionsFrom(const ParameterRegistry& registry);

}  // namespace tankside::core
