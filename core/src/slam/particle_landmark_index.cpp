#include "tankside/core/slam/particle_landmark_index.h"

#include <algorithm>
#include <cmath>

namespace tankside::core {

void ParticleLandmarkIndex::refresh(int slot, const std::vector<Particle>& particles) {
  if (slot >= slotCount()) summaries_.resize(static_cast<std::size_t>(slot) + 1);
  Summary summary;
  for (const Particle& p : particles) {
    const ParticleLandmark* landmark = p.landmarks.find(slot);
    if (landmark == nullptr) continue;
    summary.box.extend(landmark->mean_m);
    summary.max_variance_m2 = std::max(summary.max_variance_m2, largestEigenvalue(landmark->covariance_m2));
    ++summary.holders;
  }
  summaries_[static_cast<std::size_t>(slot)] = summary;
}

void ParticleLandmarkIndex::refresh(const std::vector<int>& slots, const std::vector<Particle>& particles) {
  if (slots.empty()) return;
  if (slots.back() >= slotCount()) summaries_.resize(static_cast<std::size_t>(slots.back()) + 1);
  std::vector<Summary> fresh(slots.size());
  for (const Particle& p : particles) {
    p.landmarks.findSorted(slots.data(), slots.size(), [&](std::size_t i, const ParticleLandmark& landmark) {
      Summary& summary = fresh[i];
      summary.box.extend(landmark.mean_m);
      summary.max_variance_m2 = std::max(summary.max_variance_m2, largestEigenvalue(landmark.covariance_m2));
      ++summary.holders;
    });
  }
  for (std::size_t i = 0; i < slots.size(); ++i) summaries_[static_cast<std::size_t>(slots[i])] = fresh[i];
}

std::vector<int> ParticleLandmarkIndex::near(const Eigen::AlignedBox2d& observed, double scale,
                                             double observation_variance_m2, double min_radius_m) const {
  std::vector<int> slots;
  for (std::size_t s = 0; s < summaries_.size(); ++s) {
    const Summary& summary = summaries_[s];
    if (summary.holders == 0) continue;
    const double radius =
        std::max(min_radius_m, scale * std::sqrt(summary.max_variance_m2 + observation_variance_m2));
    if (summary.box.squaredExteriorDistance(observed) <= radius * radius) slots.push_back(static_cast<int>(s));
  }
  return slots;
}

}  // namespace tankside::core
