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
//    compatible piecewise is not accepted.
//  - known ids: the source's ids, still gated (a misread barcode is an outlier to reject).

#include <string>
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

  void check() const;
};

// Chi-square quantile for `dof` degrees of freedom at `probability`: exact for 1 and for even
// dof (the joint gates), Wilson-Hilferty (within 1%) for odd dof above 1.
double chiSquareQuantile(double probability, int dof);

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
  // Joint innovation covariance of several (observation, slot) pairs, 2k x 2k.
  virtual Eigen::MatrixXd jointInnovationCovariance(const std::vector<Observation>& observations,
                                                    const std::vector<std::pair<int, int>>& pairs) const = 0;
};

// One decision per observation: a landmark slot, kNewLandmark or kRejected.
std::vector<int> associate(const AssociationModel& model, const std::vector<Observation>& observations,
                           const AssociationOptions& options);

}  // namespace tankside::core
