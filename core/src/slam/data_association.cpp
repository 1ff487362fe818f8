#include "tankside/core/slam/data_association.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "tankside/core/slam/slam_parameters.h"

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

// NIS, innovation and its covariance of every (observation, landmark) pair, in flat arrays.
class Pairwise {
 public:
  Pairwise(std::size_t observations, std::size_t landmarks)
      : landmarks_(landmarks),
        nis_(observations * landmarks),
        nu_(observations * landmarks),
        S_(observations * landmarks) {}
  std::size_t landmarks() const { return landmarks_; }
  double& nis(std::size_t i, std::size_t j) { return nis_[i * landmarks_ + j]; }
  double nis(std::size_t i, std::size_t j) const { return nis_[i * landmarks_ + j]; }
  Eigen::Vector2d& nu(std::size_t i, std::size_t j) { return nu_[i * landmarks_ + j]; }
  const Eigen::Vector2d& nu(std::size_t i, std::size_t j) const { return nu_[i * landmarks_ + j]; }
  Eigen::Matrix2d& S(std::size_t i, std::size_t j) { return S_[i * landmarks_ + j]; }
  const Eigen::Matrix2d& S(std::size_t i, std::size_t j) const { return S_[i * landmarks_ + j]; }

 private:
  std::size_t landmarks_;
  std::vector<double> nis_;
  std::vector<Eigen::Vector2d> nu_;
  std::vector<Eigen::Matrix2d> S_;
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
        p.S(i, jj).setIdentity();
        continue;
      }
      model.innovation(observations[i], j, &p.nu(i, jj), &p.S(i, jj));
      p.nis(i, jj) = nis(p.nu(i, jj), p.S(i, jj));
    }
  }
  return p;
}

double smallestNis(const Pairwise& p, std::size_t i) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < p.landmarks(); ++j) best = std::min(best, p.nis(i, j));
  return best;
}

// Joint compatibility branch and bound. The hypothesis on the current path is a stack of
// pairings; its joint innovation covariance S is factorised as L L^T, and w = L^-1 nu, so
// that its joint NIS is |w|^2. Pushing a pairing appends two rows to L and two entries to w
// (a triangular solve against the cross-covariances, O(k^2)); popping drops them.
class JointSearch {
 public:
  JointSearch(const AssociationModel& model, const std::vector<Observation>& observations,
              const Pairwise& p, const AssociationGates& gates, long max_nodes)
      : model_(model),
        observations_(observations),
        p_(p),
        gates_(gates),
        independent_(model.landmarksIndependent()),
        max_nodes_(max_nodes) {
    const double gate = gates.match();
    candidates_.resize(observations.size());
    for (std::size_t i = 0; i < observations.size(); ++i) {
      for (std::size_t j = 0; j < p.landmarks(); ++j) {
        if (p.nis(i, j) <= gate) candidates_[i].push_back(static_cast<int>(j));
      }
      // The most likely pairing first: the first complete hypothesis is the greedy one.
      std::sort(candidates_[i].begin(), candidates_[i].end(), [&](int a, int b) {
        return p.nis(i, static_cast<std::size_t>(a)) < p.nis(i, static_cast<std::size_t>(b));
      });
    }
    // Observations with the fewest candidates first (they branch least); those with none last,
    // so that the bound cuts them off.
    for (std::size_t i = 0; i < observations.size(); ++i) {
      if (!candidates_[i].empty()) order_.push_back(i);
    }
    std::stable_sort(order_.begin(), order_.end(),
                     [&](std::size_t a, std::size_t b) { return candidates_[a].size() < candidates_[b].size(); });
    used_.assign(p.landmarks(), 0);
    current_.assign(observations.size(), -1);
    best_ = current_;
    if (!independent_) {
      const auto capacity = static_cast<Eigen::Index>(2 * order_.size());
      L_ = Eigen::MatrixXd::Zero(capacity, capacity);
      w_ = Eigen::VectorXd::Zero(capacity);
    }
  }

  std::vector<int> run() {
    search(0, 0.0);
    if (!exhausted_) return best_;
    return unambiguous();
  }

  bool exhausted() const { return exhausted_; }
  long nodes() const { return nodes_; }
  // Joint NIS and pairings of the result of run().
  double resultNis() const { return result_nis_; }
  int resultPairings() const { return result_pairings_; }

 private:
  // Joint NIS with pairing (i, slot) added to the stack, or infinity when S is not positive
  // definite; on success the factor's new rows are written (commit with pairs_.push_back).
  double tryPush(std::size_t i, int slot, double nis_so_far) {
    const auto j = static_cast<std::size_t>(slot);
    if (independent_) return nis_so_far + p_.nis(i, j);
    const auto k = static_cast<Eigen::Index>(pairs_.size());
    const Eigen::Index r = 2 * k;
    Eigen::Matrix2d D = p_.S(i, j);
    Eigen::Vector2d innovation = p_.nu(i, j);
    if (k > 0) {
      Eigen::MatrixXd C(r, 2);
      const std::pair<int, int> added(static_cast<int>(i), slot);
      for (Eigen::Index a = 0; a < k; ++a) {
        C.middleRows<2>(2 * a) = model_.innovationCrossCovariance(observations_, pairs_[static_cast<std::size_t>(a)], added);
      }
      const Eigen::MatrixXd X = L_.topLeftCorner(r, r).triangularView<Eigen::Lower>().solve(C);  // r x 2
      D -= X.transpose() * X;
      innovation -= X.transpose() * w_.head(r);
      L_.block(r, 0, 2, r) = X.transpose();
    }
    // 2x2 Cholesky of D.
    if (!(D(0, 0) > 0.0)) return std::numeric_limits<double>::infinity();
    const double l00 = std::sqrt(D(0, 0));
    const double l10 = D(1, 0) / l00;
    const double rest = D(1, 1) - l10 * l10;
    if (!(rest > 0.0) || !std::isfinite(rest)) return std::numeric_limits<double>::infinity();
    const double l11 = std::sqrt(rest);
    L_(r, r) = l00;
    L_(r, r + 1) = 0.0;
    L_(r + 1, r) = l10;
    L_(r + 1, r + 1) = l11;
    const double w0 = innovation(0) / l00;
    const double w1 = (innovation(1) - l10 * w0) / l11;
    w_(r) = w0;
    w_(r + 1) = w1;
    return nis_so_far + w0 * w0 + w1 * w1;
  }

  // Depth-first over order_[depth...]; `nis_so_far` is the joint NIS of the stack.
  void search(std::size_t depth, double nis_so_far) {
    if (exhausted_) return;
    if (++nodes_ > max_nodes_) {
      exhausted_ = true;
      return;
    }
    const int pairings = static_cast<int>(pairs_.size());
    const int remaining = static_cast<int>(order_.size() - depth);
    if (pairings + remaining < best_pairings_) return;  // cannot beat the best
    if (depth == order_.size()) {
      if (pairings > best_pairings_ || (pairings == best_pairings_ && nis_so_far < best_nis_)) {
        best_pairings_ = pairings;
        best_nis_ = nis_so_far;
        best_ = current_;
        result_nis_ = nis_so_far;
        result_pairings_ = pairings;
      }
      return;
    }
    const std::size_t i = order_[depth];
    for (const int slot : candidates_[i]) {
      if (used_[static_cast<std::size_t>(slot)] != 0) continue;
      const double joint = tryPush(i, slot, nis_so_far);
      if (!(joint <= gates_.joint(pairings + 1))) continue;
      pairs_.emplace_back(static_cast<int>(i), slot);
      used_[static_cast<std::size_t>(slot)] = 1;
      current_[i] = slot;
      search(depth + 1, joint);
      current_[i] = -1;
      used_[static_cast<std::size_t>(slot)] = 0;
      pairs_.pop_back();
      if (exhausted_) return;
    }
    search(depth + 1, nis_so_far);  // observation i left unpaired
  }

  // The fallback of an exhausted search: pairings with one candidate that no other
  // observation shares, kept while jointly compatible; every other observation unpaired.
  std::vector<int> unambiguous() {
    std::vector<int> claims(p_.landmarks(), 0);
    for (const std::size_t i : order_) {
      for (const int slot : candidates_[i]) ++claims[static_cast<std::size_t>(slot)];
    }
    std::vector<int> result(observations_.size(), -1);
    pairs_.clear();
    double total = 0.0;
    for (const std::size_t i : order_) {
      if (candidates_[i].size() != 1 || claims[static_cast<std::size_t>(candidates_[i].front())] != 1) continue;
      const int slot = candidates_[i].front();
      const double joint = tryPush(i, slot, total);
      if (!(joint <= gates_.joint(static_cast<int>(pairs_.size()) + 1))) continue;
      pairs_.emplace_back(static_cast<int>(i), slot);
      total = joint;
      result[i] = slot;
    }
    result_nis_ = total;
    result_pairings_ = static_cast<int>(pairs_.size());
    return result;
  }

  const AssociationModel& model_;
  const std::vector<Observation>& observations_;
  const Pairwise& p_;
  const AssociationGates& gates_;
  bool independent_;
  long max_nodes_;
  std::vector<std::vector<int>> candidates_;
  std::vector<std::size_t> order_;  // observations with a candidate, fewest candidates first
  std::vector<char> used_;          // per landmark: paired on the current path
  std::vector<std::pair<int, int>> pairs_;  // the current path's pairings, in push order
  Eigen::MatrixXd L_;
  Eigen::VectorXd w_;
  std::vector<int> current_;
  std::vector<int> best_;
  int best_pairings_ = -1;
  double best_nis_ = std::numeric_limits<double>::infinity();
  long nodes_ = 0;
  bool exhausted_ = false;
  double result_nis_ = 0.0;
  int result_pairings_ = 0;
};

}  // namespace

Eigen::Matrix2d AssociationModel::innovationCrossCovariance(const std::vector<Observation>& observations,
                                                            std::pair<int, int> a, std::pair<int, int> b) const {
  return jointInnovationCovariance(observations, {a, b}).block<2, 2>(0, 2);
}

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

void AssociationOptions::check(std::string_view filter) const {
  const ParameterRegistry& specs = slamParameterCatalogue();
  const std::string prefix = std::string(filter) + ".";
  requireParameterValue(specs, prefix + "gate_m", gate_m);
  requireParameterValue(specs, prefix + "gate_probability", gate_probability);
  requireParameterValue(specs, prefix + "new_landmark_probability", new_landmark_probability);
  requireParameterValue(specs, prefix + "known_id_gate_probability", known_id_gate_probability);
  requireParameterValue(specs, prefix + "max_search_nodes", max_search_nodes);
  if (new_landmark_probability < gate_probability) {
    throw std::invalid_argument(prefix + "new_landmark_probability must be at least " + prefix + "gate_probability");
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
// Joint gates up to this many pairings are exact and precomputed; beyond, Wilson-Hilferty
// (within 0.1 % at 128 degrees of freedom and better above), from a normal quantile computed
// once: the search asks for a gate at every node.
constexpr int kPrecomputedJointGates = 64;

double wilsonHilferty(double z, int dof) {
  const double k = dof;
  const double t = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  return k * t * t * t;
}
}  // namespace

AssociationGates::AssociationGates(const AssociationOptions& options)
    : probability_(options.gate_probability),
      match_(chiSquareQuantile(options.gate_probability, 2)),
      new_landmark_(chiSquareQuantile(options.new_landmark_probability, 2)),
      known_id_(chiSquareQuantile(options.known_id_gate_probability, 2)) {
  joint_.push_back(0.0);
  for (int k = 1; k <= kPrecomputedJointGates; ++k) joint_.push_back(chiSquareQuantile(probability_, 2 * k));
  z_ = normalQuantile(probability_);
}

double AssociationGates::joint(int pairings) const {
  if (pairings >= 0 && pairings < static_cast<int>(joint_.size())) return joint_[static_cast<std::size_t>(pairings)];
  return wilsonHilferty(z_, 2 * pairings);
}

std::vector<int> associate(const AssociationModel& model, const std::vector<Observation>& observations,
                           const AssociationOptions& options) {
  return associate(model, observations, options, AssociationGates(options));
}

std::vector<int> associate(const AssociationModel& model, const std::vector<Observation>& observations,
                           const AssociationOptions& options, const AssociationGates& gates,
                           AssociationStats* stats) {
  AssociationStats local;
  AssociationStats& st = stats != nullptr ? *stats : local;
  st = AssociationStats{};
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
      const double value = nis(nu, S);
      result[i] = value <= gate ? slot : kRejected;
      if (result[i] >= 0) {
        st.nis += value;
        st.nis_dof += 2;
      }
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
    for (std::size_t i = 0; i < observations.size(); ++i) {
      if (result[i] < 0) continue;
      st.nis += p.nis(i, static_cast<std::size_t>(result[i]));
      st.nis_dof += 2;
    }
    return result;
  }

  // Joint compatibility.
  JointSearch search(model, observations, p, gates, options.max_search_nodes);
  const std::vector<int> paired = search.run();
  st.search_nodes = search.nodes();
  st.budget_exhausted = search.exhausted();
  st.nis = search.resultNis();
  st.nis_dof = 2 * search.resultPairings();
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
