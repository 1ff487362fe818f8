#include "tankside/core/slam/landmark_lifecycle.h"

#include <cmath>
#include <stdexcept>

namespace tankside::core {

void LandmarkLifecycleOptions::check() const {
  if (confirm_sightings < 1) {
    throw std::invalid_argument("landmark confirm_sightings = " + std::to_string(confirm_sightings) +
                                " must be >= 1");
  }
  if (max_landmarks < 1) {
    throw std::invalid_argument("landmark max_landmarks = " + std::to_string(max_landmarks) + " must be >= 1");
  }
  if (!(tentative_timeout_s > 0.0) || !std::isfinite(tentative_timeout_s)) {
    throw std::invalid_argument("landmark tentative_timeout_s = " + std::to_string(tentative_timeout_s) +
                                " must be > 0");
  }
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
