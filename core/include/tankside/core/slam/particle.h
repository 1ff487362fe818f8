#pragma once
// One FastSLAM particle (seed paper eq. 38): a pose hypothesis, its importance weight and its
// own map of landmark EKFs. The map is persistent, so copying a particle at resampling copies
// a root pointer, not the landmarks.

#include <vector>

#include "tankside/core/model/pose2.h"
#include "tankside/core/slam/particle_landmark.h"
#include "tankside/core/slam/persistent_landmark_map.h"

namespace tankside::core {

struct Particle {
  Pose2 world_from_body;
  double log_weight = 0.0;  // normalised across the particle set
  // This particle's hypothesis of how late commanded velocity changes take effect (s), drawn
  // at the start (FastSlamOptions::velocity_lag_sigma_s); resampling keeps the lags that
  // explain the sightings.
  double velocity_lag_s = 0.0;
  // Indexed by the filter's landmark slots, which are shared by all particles: slot s holds
  // every particle's estimate of the same landmark hypothesis (the same id).
  PersistentLandmarkMap<ParticleLandmark> landmarks;
  // Slots of this particle's landmarks that are still tentative: the only ones the lifecycle
  // has to look at each step. Small, so copying it at resampling is cheap.
  std::vector<int> tentative_slots;
};

}  // namespace tankside::core
