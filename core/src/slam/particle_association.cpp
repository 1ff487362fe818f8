#include "tankside/core/slam/particle_association.h"

#include <algorithm>

#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::core {

AssociationCandidates::AssociationCandidates(const std::vector<std::vector<int>>& per_observation) {
  for (const auto& list : per_observation) slots_.insert(slots_.end(), list.begin(), list.end());
  std::sort(slots_.begin(), slots_.end());
  slots_.erase(std::unique(slots_.begin(), slots_.end()), slots_.end());
  allowed_.assign(per_observation.size() * slots_.size(), 0);
  for (std::size_t i = 0; i < per_observation.size(); ++i) {
    std::size_t index = 0;
    for (const int slot : per_observation[i]) {  // both ascending: one merge pass
      while (index < slots_.size() && slots_[index] < slot) ++index;
      if (index < slots_.size() && slots_[index] == slot) allowed_[i * slots_.size() + index] = 1;
    }
  }
}

ParticleAssociationModel::ParticleAssociationModel(const Particle& particle, const AssociationCandidates& candidates,
                                                   const std::unordered_map<int, int>& slot_of_id)
    : particle_(particle), candidates_(candidates), slot_of_id_(slot_of_id) {
  const std::vector<int>& slots = candidates.slots();
  particle.landmarks.findSorted(slots.data(), slots.size(), [&](std::size_t i, const ParticleLandmark& landmark) {
    held_.push_back(i);
    landmarks_.push_back(&landmark);
  });
}

int ParticleAssociationModel::slotOfId(int id) const {
  const auto it = slot_of_id_.find(id);
  if (it == slot_of_id_.end()) return -1;
  for (std::size_t i = 0; i < held_.size(); ++i) {
    if (filterSlot(static_cast<int>(i)) == it->second) return static_cast<int>(i);
  }
  return -1;
}

void ParticleAssociationModel::innovation(const Observation& obs, int index, Eigen::Vector2d* nu,
                                          Eigen::Matrix2d* S) const {
  const LandmarkInnovation in =
      landmarkInnovation(particle_.world_from_body, *landmarks_[static_cast<std::size_t>(index)], obs);
  *nu = in.nu;
  *S = in.S;
}

Eigen::Vector2d ParticleAssociationModel::observedPosition(const Observation& obs) const {
  return landmarkFromRangeBearing(particle_.world_from_body, obs.range_bearing);
}

Eigen::Vector2d ParticleAssociationModel::landmarkPosition(int index) const {
  return landmarks_[static_cast<std::size_t>(index)]->mean_m;
}

Eigen::MatrixXd ParticleAssociationModel::jointInnovationCovariance(
    const std::vector<Observation>& observations, const std::vector<std::pair<int, int>>& pairs) const {
  const auto k = static_cast<Eigen::Index>(pairs.size());
  std::vector<Eigen::Matrix2d> H(pairs.size());
  for (std::size_t a = 0; a < pairs.size(); ++a) {
    predictRangeBearing(particle_.world_from_body, landmarks_[static_cast<std::size_t>(pairs[a].second)]->mean_m,
                        nullptr, &H[a]);
  }
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(2 * k, 2 * k);
  for (std::size_t a = 0; a < pairs.size(); ++a) {
    for (std::size_t b = a; b < pairs.size(); ++b) {
      if (pairs[a].second != pairs[b].second) continue;  // independent landmarks: a zero block
      const Eigen::Matrix2d& sigma = landmarks_[static_cast<std::size_t>(pairs[a].second)]->covariance_m2;
      Eigen::Matrix2d block = H[a] * sigma * H[b].transpose();
      if (a == b) block += observations[static_cast<std::size_t>(pairs[a].first)].covariance;
      const auto ia = 2 * static_cast<Eigen::Index>(a);
      const auto ib = 2 * static_cast<Eigen::Index>(b);
      S.block<2, 2>(ia, ib) = block;
      S.block<2, 2>(ib, ia) = block.transpose();
    }
  }
  return S;
}

}  // namespace tankside::core
