#pragma once
// EKF SLAM with point landmarks (seed paper section 5, eqs. 18-34).
//
// State: [x, y, theta, m1x, m1y, ...] in the world frame. Done the way that scales:
//  - prediction touches only the pose rows and columns (O(n));
//  - each observation is applied on its own with the two non-zero blocks of H, in Joseph
//    form as one rank-4 pass over the covariance (O(n^2), no n x n temporaries);
//  - augmentation fills the new rows from the pose rows (eqs. 32-34);
//  - headings and bearings are wrapped; the covariance is kept symmetric;
//  - with first_estimate_jacobians (the default), the Jacobians are those of the
//    first-estimates EKF (Huang, Mourikis and Roumeliotis, 2008): the prediction's G from the
//    positions predicted at consecutive steps, and H at the pose as predicted and at each
//    landmark's first estimate. Jacobians at the latest estimates let the filter gain
//    information about the global heading, which no relative sighting carries: the standard
//    EKF SLAM grows overconfident in its heading, and then wrong. Evaluated at fixed points,
//    the linearised system keeps the nonlinear one's unobservable directions.
// The covariance lives in a buffer with spare capacity, so adding a landmark does not copy it.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"
#include "tankside/core/model/snapshot.h"
#include "tankside/core/model/stamp.h"
#include "tankside/core/slam/consistency_monitor.h"
#include "tankside/core/slam/data_association.h"
#include "tankside/core/slam/landmark_lifecycle.h"
#include "tankside/core/slam/motion_model.h"
#include "tankside/core/slam/observation.h"
#include "tankside/core/slam/slam_filter.h"

namespace tankside::core {

struct EkfSlamOptions {
  AssociationOptions association;
  LandmarkLifecycleOptions lifecycle;
  bool first_estimate_jacobians = true;
  // The windowed NIS check (consistency_monitor.h) and, when it finds the filter
  // overconfident, recovery: the pose uncertainty widened by the window's NIS per degree of
  // freedom (widenPoseUncertainty), and a new window.
  ConsistencyMonitorOptions consistency;
  bool consistency_recovery = true;
  void check() const;
};

class EkfSlam : public SlamFilter, private AssociationModel {
 public:
  EkfSlam(const EkfSlamOptions& options, const Pose2& initial_pose,
          const Eigen::Matrix3d& initial_covariance);

  const char* name() const override { return "ekf"; }
  std::unique_ptr<SlamFilter> clone() const override { return std::make_unique<EkfSlam>(*this); }
  void predict(const PoseIncrement& increment) override;
  void predictWithAbsoluteHeading(const Eigen::Vector2d& translation_m,
                                  const Eigen::Matrix2d& translation_covariance_m2,
                                  double heading_rad, double heading_sigma_rad) override;
  void correctHeading(double heading_rad, double sigma_rad) override;
  // Associates the set, applies matched observations, adds new landmarks, and ages the rest.
  CorrectionReport correct(const std::vector<Observation>& observations, Stamp stamp) override;
  // The pose block grows by (factor - 1) times itself; cross-covariances are kept.
  void widenPoseUncertainty(double factor) override;

  // Lower-level steps (tests, benchmarks): apply one observation to landmark `slot` (false,
  // changing nothing, when its innovation covariance is not positive definite), or add it.
  bool update(int slot, const Observation& observation);
  int augment(const Observation& observation, int id);

  Pose2 pose() const override;
  Eigen::Matrix3d poseCovariance() const override;
  int landmarkCount() const override { return static_cast<int>(landmarks_.size()); }
  Eigen::Vector2d landmarkPosition(int slot) const override;
  Eigen::Matrix2d landmarkCovariance(int slot) const;
  const LandmarkRecord& landmarkRecord(int slot) const { return landmarks_[static_cast<std::size_t>(slot)]; }
  Eigen::Index dimension() const { return dim_; }
  // The active covariance block (dimension() x dimension()).
  Eigen::Block<const Eigen::MatrixXd> covariance() const { return P_.topLeftCorner(dim_, dim_); }

  void fillSnapshot(Snapshot& snapshot) const override;
  const ConsistencyMonitor* consistencyMonitor() const override { return &monitor_; }

 private:
  // AssociationModel
  int slotOfId(int id) const override;
  void innovation(const Observation& obs, int slot, Eigen::Vector2d* nu,
                  Eigen::Matrix2d* S) const override;
  Eigen::Vector2d observedPosition(const Observation& obs) const override;
  Eigen::MatrixXd jointInnovationCovariance(const std::vector<Observation>& observations,
                                            const std::vector<std::pair<int, int>>& pairs) const override;
  Eigen::Matrix2d innovationCrossCovariance(const std::vector<Observation>& observations, std::pair<int, int> a,
                                            std::pair<int, int> b) const override;

  void reserve(Eigen::Index dimension);
  void removeLandmark(int slot);
  void symmetrise();
  bool applyUpdate(const Eigen::MatrixXd& PHt, const Eigen::MatrixXd& S, const Eigen::VectorXd& nu);

  EkfSlamOptions options_;
  AssociationGates gates_;
  Eigen::VectorXd x_;  // capacity-sized; first dim_ entries active
  Eigen::MatrixXd P_;  // capacity-sized; top-left dim_ x dim_ active
  Eigen::Index dim_ = 3;
  std::vector<LandmarkRecord> landmarks_;
  std::vector<Eigen::Vector2d> first_estimates_;  // per landmark, where augment() put it
  Eigen::Vector3d predicted_pose_ = Eigen::Vector3d::Zero();  // after the last prediction
  // Range-bearing Jacobians for `slot`: at the first estimates, or at the current ones.
  void measurementJacobians(int slot, Eigen::Matrix<double, 2, 3>* Hp, Eigen::Matrix2d* Hl) const;
  ConsistencyMonitor monitor_;
  std::uint64_t updates_since_symmetrise_ = 0;
  int next_id_ = 0;
};

}  // namespace tankside::core
