#pragma once
// Which landmark slots are worth testing against an observation, for all particles at once.
//
// For every slot the index keeps a box around the particles' means of that landmark and the
// largest variance any particle gives it. A landmark m seen at world point o (in one particle)
// has a normalised innovation of about d^T (Sigma + Fz Q Fz^T)^-1 d with d = m - o, at least
// |d|^2 / (lambda_max(Sigma) + lambda_max(Fz Q Fz^T)). So a slot whose box is farther than
// scale * sqrt(that variance) from the box of an observation's world points over all particles
// is outside every particle's gate: association can skip it, and each particle then tests a
// handful of landmarks instead of all of them.
//
// The summaries are supersets: refresh() recomputes a slot from the current particles after it
// changed; resampling only removes particles, so the boxes stay valid.

#include <vector>

#include <Eigen/Geometry>

#include "tankside/core/slam/particle.h"

namespace tankside::core {

class ParticleLandmarkIndex {
 public:
  void refresh(int slot, const std::vector<Particle>& particles);
  // The same for several slots (ascending, no repeats), one tree descent per particle.
  void refresh(const std::vector<int>& slots, const std::vector<Particle>& particles);

  // Slots (ascending) that some particle holds within
  // max(min_radius_m, scale * sqrt(max_variance(slot) + observation_variance_m2)) of `observed`.
  std::vector<int> near(const Eigen::AlignedBox2d& observed, double scale, double observation_variance_m2,
                        double min_radius_m) const;

  int slotCount() const { return static_cast<int>(summaries_.size()); }
  int holders(int slot) const { return summaries_[static_cast<std::size_t>(slot)].holders; }

 private:
  struct Summary {
    Eigen::AlignedBox2d box;  // empty when no particle holds the slot
    double max_variance_m2 = 0.0;
    int holders = 0;
  };
  std::vector<Summary> summaries_;
};

}  // namespace tankside::core
