#pragma once
// A particle's side of data association: the AssociationModel that associate() queries, over
// the particle's own pose and landmark EKFs.
//
// Given the pose, the landmarks of a particle are independent, so the joint innovation
// covariance of several pairings is block-diagonal (a block off the diagonal only where two
// pairings name the same landmark). The model exposes only `candidate_slots`, the landmarks
// that can lie near some observation (ParticleLandmarkIndex): the others are outside every
// gate and would not change any decision, so association does not cost O(landmarks).

#include <unordered_map>
#include <vector>

#include "tankside/core/slam/data_association.h"
#include "tankside/core/slam/particle.h"

namespace tankside::core {

class ParticleAssociationModel : public AssociationModel {
 public:
  // `candidate_slots` are filter slots; slots the particle does not hold are left out.
  // `slot_of_id` maps known ids to filter slots (may be empty).
  ParticleAssociationModel(const Particle& particle, const std::vector<int>& candidate_slots,
                           const std::unordered_map<int, int>& slot_of_id);
  // The same, with the candidates of each observation apart (ascending filter slots, one list
  // per observation): an observation is tested only against its own candidates.
  ParticleAssociationModel(const Particle& particle, const std::vector<std::vector<int>>& candidates_per_observation,
                           const std::unordered_map<int, int>& slot_of_id);

  // The filter slot behind an association index.
  int filterSlot(int index) const { return slots_[static_cast<std::size_t>(index)]; }

  int landmarkCount() const override { return static_cast<int>(slots_.size()); }
  int slotOfId(int id) const override;
  void innovation(const Observation& obs, int index, Eigen::Vector2d* nu, Eigen::Matrix2d* S) const override;
  Eigen::Vector2d observedPosition(const Observation& obs) const override;
  Eigen::Vector2d landmarkPosition(int index) const override;
  bool landmarksIndependent() const override { return true; }
  bool canMatch(std::size_t observation, int index) const override;
  Eigen::MatrixXd jointInnovationCovariance(const std::vector<Observation>& observations,
                                            const std::vector<std::pair<int, int>>& pairs) const override;

 private:
  const Particle& particle_;
  const std::unordered_map<int, int>& slot_of_id_;
  std::vector<int> slots_;
  std::vector<const ParticleLandmark*> landmarks_;
  std::size_t observations_ = 0;  // 0: every pair allowed
  std::vector<char> allowed_;     // [observation * slots + index]
};

}  // namespace tankside::core
