#include "tankside/core/slam/data_association.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace tankside::core {

namespace {

double normalQuantile(double p) {
  // Bisection on the normal CDF: slow in theory, but it runs once per option change.
  double lo = -40.0;
  double hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double cdf = 0.5 * std::erfc(-mid / std::sqrt(2.0));
    (cdf < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double nis(const Eigen::Vector2d& nu, const Eigen::Matrix2d& S) {
  const Eigen::LDLT<Eigen::Matrix2d> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::numeric_limits<double>::infinity();
  return nu.dot(ldlt.solve(nu));
}

// NIS and innovation of every (observation, landmark) pair, in two flat arrays.
class Pairwise {
 public:
  Pairwise(std::size_t observations, std::size_t landmarks)
      : landmarks_(landmarks), nis_(observations * landmarks), nu_(observations * landmarks) {}
  std::size_t landmarks() const { return landmarks_; }
  double& nis(std::size_t i, std::size_t j) { return nis_[i * landmarks_ + j]; }
  double nis(std::size_t i, std::size_t j) const { return nis_[i * landmarks_ + j]; }
  Eigen::Vector2d& nu(std::size_t i, std::size_t j) { return nu_[i * landmarks_ + j]; }
  const Eigen::Vector2d& nu(std::size_t i, std::size_t j) const { return nu_[i * landmarks_ + j]; }

 private:
  std::size_t landmarks_;
  std::vector<double> nis_;
  std::vector<Eigen::Vector2d> nu_;
};

Pairwise pairwise(const AssociationModel& model, const std::vector<Observation>& observations) {
  const int n = model.landmarkCount();
  Pairwise p(observations.size(), static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < observations.size(); ++i) {
    for (int j = 0; j < n; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      if (!model.canMatch(i, j)) {
        p.nis(i, jj) = std::numeric_limits<double>::infinity();
        p.nu(i, jj).setZero();
        continue;
      }
      Eigen::Matrix2d S;
      model.innovation(observations[i], j, &p.nu(i, jj), &S);
      p.nis(i, jj) = nis(p.nu(i, jj), S);
    }
  }
  return p;
}

double smallestNis(const Pairwise& p, std::size_t i) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < p.landmarks(); ++j) best = std::min(best, p.nis(i, j));
  return best;
}

class JointSearch {
 public:
  JointSearch(const AssociationModel& model, const std::vector<Observation>& observations,
              const Pairwise& p, const AssociationGates& gates)
      : model_(model), observations_(observations), p_(p), gates_(gates), independent_(model.landmarksIndependent()) {
    const double gate = gates.match();
    candidates_.resize(observations.size());
    for (std::size_t i = 0; i < observations.size(); ++i) {
      for (std::size_t j = 0; j < p.landmarks(); ++j) {
        if (p.nis(i, j) <= gate) candidates_[i].push_back(static_cast<int>(j));
      }
    }
    current_.assign(observations.size(), -1);
    best_ = current_;
  }

  std::vector<int> run() {
    search(0, 0, 0.0);
    return best_;
  }

 private:
  double jointNis(const std::vector<std::pair<int, int>>& pairs) const {
    const auto k = static_cast<Eigen::Index>(pairs.size());
    Eigen::VectorXd nu(2 * k);
    for (Eigen::Index a = 0; a < k; ++a) {
      nu.segment<2>(2 * a) = p_.nu(static_cast<std::size_t>(pairs[static_cast<std::size_t>(a)].first),
                                   static_cast<std::size_t>(pairs[static_cast<std::size_t>(a)].second));
    }
    const Eigen::MatrixXd S = model_.jointInnovationCovariance(observations_, pairs);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::numeric_limits<double>::infinity();
    return nu.dot(ldlt.solve(nu));
  }

  // `nis_so_far` is the joint NIS of the pairings made so far (used only with independent
  // landmarks, where it is their sum).
  void search(std::size_t i, int pairings, double nis_so_far) {
    const int remaining = static_cast<int>(observations_.size() - i);
    if (pairings + remaining < best_pairings_) return;  // cannot beat the best
    if (i == observations_.size()) {
      const double value = pairings == 0 ? 0.0 : independent_ ? nis_so_far : jointNis(pairsOf(current_));
      if (pairings > best_pairings_ || (pairings == best_pairings_ && value < best_nis_)) {
        best_pairings_ = pairings;
        best_nis_ = value;
        best_ = current_;
      }
      return;
    }
    for (const int slot : candidates_[i]) {
      bool used = false;
      for (std::size_t a = 0; a < i; ++a) used = used || current_[a] == slot;
      if (used) continue;
      current_[i] = slot;
      const auto k = static_cast<std::size_t>(pairings + 1);
      const double joint = independent_ ? nis_so_far + p_.nis(i, static_cast<std::size_t>(slot))
                                        : jointNis(pairsOf(current_));
      if (joint <= gates_.joint(static_cast<int>(k))) search(i + 1, pairings + 1, joint);
      current_[i] = -1;
    }
    search(i + 1, pairings, nis_so_far);  // observation i left unpaired
  }

  static std::vector<std::pair<int, int>> pairsOf(const std::vector<int>& assignment) {
    std::vector<std::pair<int, int>> pairs;
    for (std::size_t a = 0; a < assignment.size(); ++a) {
      if (assignment[a] >= 0) pairs.emplace_back(static_cast<int>(a), assignment[a]);
    }
    return pairs;
  }

  const AssociationModel& model_;
  const std::vector<Observation>& observations_;
  const Pairwise& p_;
  const AssociationGates& gates_;
  bool independent_;
  std::vector<std::vector<int>> candidates_;
  std::vector<int> current_;
  std::vector<int> best_;
  int best_pairings_ = -1;
  double best_nis_ = std::numeric_limits<double>::infinity();
};

}  // namespace

AssociationMethod associationMethodFromName(const std::string& name) {
  if (name == "nearest") return AssociationMethod::kNearest;
  if (name == "mahalanobis") return AssociationMethod::kMahalanobis;
  if (name == "joint") return AssociationMethod::kJoint;
  if (name == "known_ids") return AssociationMethod::kKnownIds;
  throw std::invalid_argument("association method '" + name +
                              "' is not one of nearest, mahalanobis, joint, known_ids");
}

const char* associationMethodName(AssociationMethod method) {
  switch (method) {
    case AssociationMethod::kNearest: return "nearest";
    case AssociationMethod::kMahalanobis: return "mahalanobis";
    case AssociationMethod::kJoint: return "joint";
    case AssociationMethod::kKnownIds: return "known_ids";
  }
  return "unknown";
}

void AssociationOptions::check() const {
  const auto probability = [](double p, const char* name) {
    if (!(p > 0.0 && p < 1.0)) {
      throw std::invalid_argument(std::string("association ") + name + " = " + std::to_string(p) +
                                  " must be in (0, 1)");
    }
  };
  if (!(gate_m > 0.0) || !std::isfinite(gate_m)) {
    throw std::invalid_argument("association gate_m = " + std::to_string(gate_m) + " must be > 0");
  }
  probability(gate_probability, "gate_probability");
  probability(new_landmark_probability, "new_landmark_probability");
  probability(known_id_gate_probability, "known_id_gate_probability");
  if (new_landmark_probability < gate_probability) {
    throw std::invalid_argument("association new_landmark_probability must be >= gate_probability");
  }
}

double chiSquareQuantile(double probability, int dof) {
  if (dof == 2) return -2.0 * std::log1p(-probability);
  if (dof % 2 == 0) {
    // Even degrees of freedom have a closed-form CDF: 1 - exp(-x/2) sum_{i<k/2} (x/2)^i / i!.
    const auto cdf = [dof](double x) {
      double term = 1.0;
      double sum = 1.0;
      for (int i = 1; i < dof / 2; ++i) {
        term *= (x / 2.0) / i;
        sum += term;
      }
      return 1.0 - std::exp(-x / 2.0) * sum;
    };
    double lo = 0.0;
    double hi = 10.0 * dof + 100.0;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (cdf(mid) < probability ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  const double z = normalQuantile(dof == 1 ? 0.5 * (1.0 + probability) : probability);
  if (dof == 1) return z * z;
  const double k = dof;
  const double t = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  return k * t * t * t;
}

namespace {
constexpr int kPrecomputedJointGates = 32;
}  // namespace

AssociationGates::AssociationGates(const AssociationOptions& options)
    : probability_(options.gate_probability),
      match_(chiSquareQuantile(options.gate_probability, 2)),
      new_landmark_(chiSquareQuantile(options.new_landmark_probability, 2)),
      known_id_(chiSquareQuantile(options.known_id_gate_probability, 2)) {
  joint_.push_back(0.0);
  for (int k = 1; k <= kPrecomputedJointGates; ++k) joint_.push_back(chiSquareQuantile(probability_, 2 * k));
}

double AssociationGates::joint(int pairings) const {
  if (pairings >= 0 && pairings < static_cast<int>(joint_.size())) return joint_[static_cast<std::size_t>(pairings)];
  return chiSquareQuantile(probability_, 2 * pairings);
}

std::vector<int> associate(const AssociationModel& model, const std::vector<Observation>& observations,
                           const AssociationOptions& options) {
  return associate(model, observations, options, AssociationGates(options));
}

std::vector<int> associate(const AssociationModel& model, const std::vector<Observation>& observations,
                           const AssociationOptions& options, const AssociationGates& gates) {
  std::vector<int> result(observations.size(), kNewLandmark);
  const int n = model.landmarkCount();
  if (observations.empty()) return result;

  if (options.method == AssociationMethod::kNearest) {
    for (std::size_t i = 0; i < observations.size(); ++i) {
      const Eigen::Vector2d world = model.observedPosition(observations[i]);
      double best = options.gate_m;
      for (int j = 0; j < n; ++j) {
        const double d = (model.landmarkPosition(j) - world).norm();
        if (d <= best) {
          best = d;
          result[i] = j;
        }
      }
    }
    return result;
  }

  if (options.method == AssociationMethod::kKnownIds) {
    const double gate = gates.knownId();
    for (std::size_t i = 0; i < observations.size(); ++i) {
      if (!observations[i].known_id) {
        result[i] = kRejected;
        continue;
      }
      const int slot = model.slotOfId(*observations[i].known_id);
      if (slot < 0) continue;  // new landmark
      Eigen::Vector2d nu;
      Eigen::Matrix2d S;
      model.innovation(observations[i], slot, &nu, &S);
      result[i] = nis(nu, S) <= gate ? slot : kRejected;
    }
    return result;
  }

  const Pairwise p = pairwise(model, observations);
  const double gate = gates.match();
  const double new_threshold = gates.newLandmark();
  if (options.method == AssociationMethod::kMahalanobis) {
    for (std::size_t i = 0; i < observations.size(); ++i) {
      int best_slot = -1;
      double best = std::numeric_limits<double>::infinity();
      for (int j = 0; j < n; ++j) {
        if (p.nis(i, static_cast<std::size_t>(j)) < best) {
          best = p.nis(i, static_cast<std::size_t>(j));
          best_slot = j;
        }
      }
      if (best <= gate) {
        result[i] = best_slot;
      } else {
        result[i] = best > new_threshold ? kNewLandmark : kRejected;
      }
    }
    // Two observations claiming one landmark: the closer keeps it.
    for (std::size_t i = 0; i < observations.size(); ++i) {
      for (std::size_t k = i + 1; k < observations.size(); ++k) {
        if (result[i] >= 0 && result[i] == result[k]) {
          const auto slot = static_cast<std::size_t>(result[i]);
          (p.nis(i, slot) <= p.nis(k, slot) ? result[k] : result[i]) = kRejected;
        }
      }
    }
    return result;
  }

  // Joint compatibility.
  const std::vector<int> paired = JointSearch(model, observations, p, gates).run();
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (paired[i] >= 0) {
      result[i] = paired[i];
    } else {
      result[i] = smallestNis(p, i) > new_threshold ? kNewLandmark : kRejected;
    }
  }
  return result;
}

}  // namespace tankside::core
