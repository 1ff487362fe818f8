#pragma once
// Whether a sensor event holds numbers a filter can use: every quantity finite where one is
// required, no larger in magnitude than kMaxReadingMagnitude (metres, radians, m/s, rad/s:
// nothing a tank vehicle measures comes near it), variances and ranges >= 0, landmark ids in
// [0, kMaxLandmarkId]. A reading that fails is skipped and counted by whoever consumes it,
// never propagated into an estimate and never written out again.

#include <cstddef>
#include <optional>
#include <string>

#include "tankside/core/model/sensor_event.h"

namespace tankside::core {

inline constexpr double kMaxReadingMagnitude = 1e6;
inline constexpr int kMaxLandmarkId = 1'000'000;
// Readings in one range scan, and sightings in one set: far beyond any sensor's.
inline constexpr std::size_t kMaxReadingsPerEvent = 100'000;

// Nullopt for a usable event, else the field and why ("heading: heading_rad nan is not
// finite"). Camera frames are checked only for being non-empty.
std::optional<std::string> implausibleReading(const SensorEvent& event);

}  // namespace tankside::core
