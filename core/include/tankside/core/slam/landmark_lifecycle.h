#pragma once
// The landmark lifecycle: a new landmark is tentative until it has been seen `confirm_sightings`
// times; a tentative landmark not seen again within `tentative_timeout_s` is dropped, so a
// spurious corner seen once does not stay in the map.

#include <string>

#include <string_view>

#include "tankside/core/model/stamp.h"

namespace tankside::core {

struct LandmarkLifecycleOptions {
  int confirm_sightings = 3;
  double tentative_timeout_s = 20.0;
  // Landmarks a map holds at most: a sighting that would add one more is refused (each one
  // costs O(n^2) memory and O(n^2) per update in the EKF).
  int max_landmarks = 2000;
  // Each value against its `<filter>.*` spec (filter "ekf" or "fastslam").
  void check(std::string_view filter) const;
};

struct LandmarkRecord {
  int id = 0;
  int sightings = 0;
  Stamp first_seen;
  Stamp last_seen;
  bool permanent = false;
};

// Counts a sighting; returns true when it made the landmark permanent.
bool recordSighting(LandmarkRecord& record, Stamp stamp, const LandmarkLifecycleOptions& options);

// True for a tentative landmark whose time has run out at `now`.
bool shouldDrop(const LandmarkRecord& record, Stamp now, const LandmarkLifecycleOptions& options);

}  // namespace tankside::core
