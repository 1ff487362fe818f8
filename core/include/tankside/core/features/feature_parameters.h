#pragma once
// Parameters of the features step (`features.*`).
//
// The rangefinder and a dense laser scanner need different numbers, so each tunable value
// exists once per profile: `features.rangefinder.inlier_distance_m` and
// `features.dense.inlier_distance_m`, and `features.profile` picks the set in force. Keeping
// both sets (rather than one set that a profile switch overwrites) means a preset file or
// `--set` never loses a value because of the order in which it was applied.
// `features.random_seed` is shared. With `features.profile` = auto (the default) each scan
// uses the set that fits its size.

#include <cstddef>
#include <optional>

#include "tankside/core/features/feature_extractor.h"
#include "tankside/core/params/parameter_registry.h"

namespace tankside::core {

void defineFeatureParameters(ParameterRegistry& registry);
// Each value alone against its `features.*` spec (the same range for both profiles): what
// LineExtractorOptions::check() and CornerDetectorOptions::check() enforce before their
// combinations. Throw std::invalid_argument naming the parameter.
void checkLineRanges(const LineExtractorOptions& lines);
void checkCornerRanges(const CornerDetectorOptions& corners);

// The options of the profile named by `features.profile`. Throws std::invalid_argument when
// the values, each valid alone, do not fit together (an inlier distance above the
// neighbourhood).
// With the profile auto, the rangefinder's.
FeatureOptions featureOptionsFrom(const ParameterRegistry& registry);
FeatureOptions featureOptionsFrom(const ParameterRegistry& registry, FeatureProfile profile);

// The profile `features.profile` names, or nullopt for auto.
std::optional<FeatureProfile> fixedFeatureProfile(const ParameterRegistry& registry);

// Scans with at least this many readings come from a dense scanner (a rangefinder frame has
// one reading per image segment, 23 by default and at most a few dozen).
inline constexpr std::size_t kDenseScanMinReadings = 60;
FeatureProfile profileForScan(std::size_t readings);

}  // namespace tankside::core
