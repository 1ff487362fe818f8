#pragma once
// Data association: which landmark produced each observation of a set (seed paper 5.3).
//
// Methods:
//  - nearest: the seed's rule. The observation placed in the world from the predicted pose
//    matches the nearest landmark within gate_m (Euclidean), else it is new.
//  - mahalanobis: each observation independently takes the landmark of smallest normalised
//    innovation squared (NIS) inside the chi-square gate; outside a wider "new" threshold it is
//    new; in between it is rejected as ambiguous.
//  - joint: joint compatibility branch and bound over the whole set (Neira & Tardos 2001),
//    so that two observations cannot both claim one landmark and a set that is only
//    compatible piecewise is not accepted. The joint NIS of a hypothesis is extended pairing
//    by pairing through a growing Cholesky factor (O(k^2) per node, not O(k^3)), and the search
//    visits at most max_search_nodes nodes: landmarks crowded together and seen together make
//    the number of hypotheses grow factorially. When the budget runs out, only the pairings
//    that admit no alternative (one candidate each way) are kept, if jointly compatible, and
//    every other observation that had a candidate is rejected: the set is ambiguous, and an
//    ambiguous sighting used for nothing costs far less than a wrong one.
//  - known ids: the source's ids, still gated (a misread barcode is an outlier to reject).

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/slam/observation.h"

namespace tankside::core {

enum class AssociationMethod { kNearest, kMahalanobis, kJoint, kKnownIds };

AssociationMethod associationMethodFromName(const std::string& name);  // throws on unknown
const char* associationMethodName(AssociationMethod method);

struct AssociationOptions {
  AssociationMethod method = AssociationMethod::kJoint;
  double gate_m = 0.5;                   // nearest: largest world distance of a match
  double gate_probability = 0.99;        // chi-square gate on the NIS (2 dof), per observation
  double new_landmark_probability = 0.9999;  // beyond this NIS to every landmark: a new one
  double known_id_gate_probability = 0.9999;  // known ids: NIS gate against outliers
  // joint: nodes of the search tree visited at most per observation set (see above).
  long max_search_nodes = 2000;

  // Each value against its `<filter>.*` spec (filter "ekf" or "fastslam", slam_parameters.cpp),
  // then the combination; throws std::invalid_argument naming the parameter.
  void check(std::string_view filter) const;
};

// Chi-square quantile for `dof` degrees of freedom at `probability`: exact for 1 and for even
// dof (the joint gates), Wilson-Hilferty (within 1%) for odd dof above 1.
double chiSquareQuantile(double probability, int dof);

// The chi-square thresholds of one AssociationOptions, computed once: a quantile costs a
// bisection, and association runs for every observation set (in FastSLAM, for every particle).
class AssociationGates {
 public:
  explicit AssociationGates(const AssociationOptions& options);
  double match() const { return match_; }              // NIS gate of one pairing (2 dof)
  double newLandmark() const { return new_landmark_; }  // beyond this NIS to all: a new landmark
  double knownId() const { return known_id_; }          // known-id outlier gate
  double joint(int pairings) const;                     // gate of k pairings (2k dof)

 private:
  double probability_;
  double match_;
  double new_landmark_;
  double known_id_;
  std::vector<double> joint_;  // [k] for k pairings, precomputed up to a typical set size
  double z_ = 0.0;             // normal quantile of the probability, for larger sets
};

// The filter's side of association: innovations of observation-landmark pairs.
class AssociationModel {
 public:
  virtual ~AssociationModel() = default;
  virtual int landmarkCount() const = 0;
  virtual int slotOfId(int id) const = 0;  // -1 when no landmark has that id
  // Innovation (z - h) and its covariance S for observation `obs` against landmark `slot`.
  virtual void innovation(const Observation& obs, int slot, Eigen::Vector2d* nu,
                          Eigen::Matrix2d* S) const = 0;
  virtual Eigen::Vector2d observedPosition(const Observation& obs) const = 0;  // world frame
  virtual Eigen::Vector2d landmarkPosition(int slot) const = 0;
  // True when the innovations of different landmarks are uncorrelated (a particle's map: the
  // pose is given). The joint NIS of pairings with distinct landmarks is then the sum of their
  // NIS, and the joint search needs no joint covariance.
  virtual bool landmarksIndependent() const { return false; }
  // False when landmark `slot` is known to lie outside every gate of observation number
  // `observation` (a spatial index said so): its innovation is then not computed.
  virtual bool canMatch(std::size_t /*observation*/, int /*slot*/) const { return true; }
  // Joint innovation covariance of several (observation, slot) pairs, 2k x 2k.
  virtual Eigen::MatrixXd jointInnovationCovariance(const std::vector<Observation>& observations,
                                                    const std::vector<std::pair<int, int>>& pairs) const = 0;
  // The 2x2 covariance between the innovations of pairs a and b (different observations and
  // landmarks): the off-diagonal block of jointInnovationCovariance({a, b}), which is how the
  // default computes it.
  virtual Eigen::Matrix2d innovationCrossCovariance(const std::vector<Observation>& observations,
                                                    std::pair<int, int> a, std::pair<int, int> b) const;
};

// What one association call did, beyond its decisions.
struct AssociationStats {
  long search_nodes = 0;          // joint: nodes of the search tree visited
  bool budget_exhausted = false;  // joint: the search stopped at max_search_nodes
  // NIS of the pairings made (joint: their joint NIS; otherwise the sum of theirs) and its
  // degrees of freedom (2 per pairing): for a consistency check of the filter.
  double nis = 0.0;
  int nis_dof = 0;
};

// One decision per observation: a landmark slot, kNewLandmark or kRejected.
std::vector<int> associate(const AssociationModel& model, const std::vector<Observation>& observations,
                           const AssociationOptions& options, const AssociationGates& gates,
                           AssociationStats* stats = nullptr);
// The same, computing the gates for this one call.
std::vector<int> associate(const AssociationModel& model, const std::vector<Observation>& observations,
                           const AssociationOptions& options);

}  // namespace tankside::core
