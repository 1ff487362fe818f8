#pragma once
// What every localisation filter offers the pipeline: EKF SLAM, FastSLAM and plain dead
// reckoning take the same controls and observations and publish the same snapshot.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"
#include "tankside/core/model/snapshot.h"
#include "tankside/core/model/stamp.h"
#include "tankside/core/slam/consistency_monitor.h"
#include "tankside/core/slam/motion_model.h"
#include "tankside/core/slam/observation.h"

namespace tankside::core {

// Outcome of one observation set.
struct CorrectionReport {
  int updated = 0;   // observations applied to existing landmarks
  int added = 0;     // new landmarks
  int rejected = 0;  // gated out or ambiguous
  std::vector<int> landmark_ids;  // per observation: the landmark id used, or -1
  // The joint search ran out of its node budget (in FastSLAM: for some particle) and fell
  // back to the unambiguous pairings.
  bool association_budget_exhausted = false;
  int refused_at_landmark_limit = 0;  // new landmarks refused because the map is full
  // Joint NIS of the pairings, against the state before this correction, and its degrees of
  // freedom (2 per pairing; 0 when nothing was paired): the consistency monitor's input.
  double nis = 0.0;
  int nis_dof = 0;
};

class SlamFilter {
 public:
  virtual ~SlamFilter() = default;

  virtual const char* name() const = 0;
  // An independent copy with the same state: continuing either gives the same numbers as
  // continuing the other (a checkpoint the station can re-run from after a seek).
  virtual std::unique_ptr<SlamFilter> clone() const = 0;
  virtual void predict(const PoseIncrement& increment) = 0;
  // Seed eqs. 15-17: the compass heading as the control's rotation.
  virtual void predictWithAbsoluteHeading(const Eigen::Vector2d& translation_m,
                                          const Eigen::Matrix2d& translation_covariance_m2,
                                          double heading_rad, double heading_sigma_rad) = 0;
  // The compass as a measurement of the heading.
  virtual void correctHeading(double heading_rad, double sigma_rad) = 0;
  virtual CorrectionReport correct(const std::vector<Observation>& observations, Stamp stamp) = 0;
  // Recovery from overconfidence (the consistency monitor found the innovations larger than
  // the filter believed): the pose uncertainty grows by `factor` (> 1) in covariance, so that
  // the next sightings can pull the pose back; what the map knows is kept.
  virtual void widenPoseUncertainty(double factor) = 0;

  virtual Pose2 pose() const = 0;
  virtual Eigen::Matrix3d poseCovariance() const = 0;
  virtual int landmarkCount() const = 0;
  virtual void fillSnapshot(Snapshot& snapshot) const = 0;
  // The filter's windowed NIS check; nullptr for a filter that takes no observations.
  virtual const ConsistencyMonitor* consistencyMonitor() const { return nullptr; }
};

}  // namespace tankside::core
