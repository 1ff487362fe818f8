#include "tankside/core/slam/landmark_lifecycle.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tankside/core/slam/slam_parameters.h"

namespace tankside::core {

void LandmarkLifecycleOptions::check(std::string_view filter) const {
  const ParameterRegistry& specs = slamParameterCatalogue();
  const std::string prefix = std::string(filter) + ".";
  requireParameterValue(specs, prefix + "confirm_sightings", confirm_sightings);
  requireParameterValue(specs, prefix + "tentative_timeout_s", tentative_timeout_s);
  requireParameterValue(specs, prefix + "max_landmarks", max_landmarks);
}

bool recordSighting(LandmarkRecord& record, Stamp stamp, const LandmarkLifecycleOptions& options) {
  ++record.sightings;
  record.last_seen = stamp;
  if (!record.permanent && record.sightings >= options.confirm_sightings) {
    record.permanent = true;
    return true;
  }
  return false;
}

bool shouldDrop(const LandmarkRecord& record, Stamp now, const LandmarkLifecycleOptions& options) {
  return !record.permanent &&
         nanosecondsToSeconds(now - record.last_seen) > options.tentative_timeout_s;
}

}  // namespace tankside::core
