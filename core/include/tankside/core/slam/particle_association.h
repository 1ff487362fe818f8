#pragma once
// A particle's side of data association: the AssociationModel that associate() queries, over
// the particle's own pose and landmark EKFs.
//
// Given the pose, the landmarks of a particle are independent, so the joint innovation
// covariance of several pairings is block-diagonal (a block off the diagonal only where two
// pairings name the same landmark). The model exposes only the candidates, the landmarks
// that can lie near some observation (ParticleLandmarkIndex), and tests each observation only
// against its own: the others are outside every gate and would not change any decision, so
// association does not cost O(landmarks).

#include <unordered_map>
#include <vector>

#include "tankside/core/slam/data_association.h"
#include "tankside/core/slam/particle.h"

namespace tankside::core {

// The candidates of one observation set, shared by all particles: the union of the
// observations' candidate slots and which observation may match which of them.
class AssociationCandidates {
 public:
  // One ascending list of filter slots per observation.
  explicit AssociationCandidates(const std::vector<std::vector<int>>& per_observation);

  const std::vector<int>& slots() const { return slots_; }  // ascending, no repeats
  bool allows(std::size_t observation, std::size_t slot_index) const {
    return allowed_[observation * slots_.size() + slot_index] != 0;
  }

 private:
  std::vector<int> slots_;
  std::vector<char> allowed_;  // [observation * slots + slot index]
};

class ParticleAssociationModel : public AssociationModel {
 public:
  // Candidates the particle does not hold are left out. `slot_of_id` maps known ids to
  // filter slots (may be empty). Both must outlive the model.
  ParticleAssociationModel(const Particle& particle, const AssociationCandidates& candidates,
                           const std::unordered_map<int, int>& slot_of_id);

  // The filter slot behind an association index.
  int filterSlot(int index) const { return candidates_.slots()[held_[static_cast<std::size_t>(index)]]; }

  // The particle's landmark behind an association index (valid while the particle's map is).
  const ParticleLandmark* landmarkAt(int index) const { return landmarks_[static_cast<std::size_t>(index)]; }

  int landmarkCount() const override { return static_cast<int>(held_.size()); }
  int slotOfId(int id) const override;
  void innovation(const Observation& obs, int index, Eigen::Vector2d* nu, Eigen::Matrix2d* S) const override;
  Eigen::Vector2d observedPosition(const Observation& obs) const override;
  Eigen::Vector2d landmarkPosition(int index) const override;
  bool landmarksIndependent() const override { return true; }
  bool canMatch(std::size_t observation, int index) const override {
    return candidates_.allows(observation, held_[static_cast<std::size_t>(index)]);
  }
  Eigen::MatrixXd jointInnovationCovariance(const std::vector<Observation>& observations,
                                            const std::vector<std::pair<int, int>>& pairs) const override;

 private:
  const Particle& particle_;
  const AssociationCandidates& candidates_;
  const std::unordered_map<int, int>& slot_of_id_;
  std::vector<std::size_t> held_;  // indices into candidates_.slots() the particle holds
  std::vector<const ParticleLandmark*> landmarks_;
};

}  // namespace tankside::core
