#include "tankside/core/slam/particle_association.h"

#include <algorithm>

#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::core {

ParticleAssociationModel::ParticleAssociationModel(const Particle& particle, const std::vector<int>& candidate_slots,
                                                   const std::unordered_map<int, int>& slot_of_id)
    : particle_(particle), slot_of_id_(slot_of_id) {
  slots_.reserve(candidate_slots.size());
  landmarks_.reserve(candidate_slots.size());
  for (const int slot : candidate_slots) {
    if (const ParticleLandmark* landmark = particle.landmarks.find(slot)) {
      slots_.push_back(slot);
      landmarks_.push_back(landmark);
    }
  }
}

ParticleAssociationModel::ParticleAssociationModel(const Particle& particle,
                                                   const std::vector<std::vector<int>>& candidates_per_observation,
                                                   const std::unordered_map<int, int>& slot_of_id)
    : particle_(particle), slot_of_id_(slot_of_id) {
  std::vector<int> all;
  for (const auto& list : candidates_per_observation) all.insert(all.end(), list.begin(), list.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  slots_.reserve(all.size());
  landmarks_.reserve(all.size());
  particle.landmarks.findSorted(all.data(), all.size(), [&](std::size_t i, const ParticleLandmark& landmark) {
    slots_.push_back(all[i]);
    landmarks_.push_back(&landmark);
  });
  observations_ = candidates_per_observation.size();
  allowed_.assign(observations_ * slots_.size(), 0);
  for (std::size_t i = 0; i < observations_; ++i) {
    const std::vector<int>& list = candidates_per_observation[i];
    std::size_t index = 0;
    for (const int slot : list) {  // both ascending: one merge pass
      while (index < slots_.size() && slots_[index] < slot) ++index;
      if (index < slots_.size() && slots_[index] == slot) allowed_[i * slots_.size() + index] = 1;
    }
  }
}

bool ParticleAssociationModel::canMatch(std::size_t observation, int index) const {
  return observations_ == 0 || allowed_[observation * slots_.size() + static_cast<std::size_t>(index)] != 0;
}

int ParticleAssociationModel::slotOfId(int id) const {
  const auto it = slot_of_id_.find(id);
  if (it == slot_of_id_.end()) return -1;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i] == it->second) return static_cast<int>(i);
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
