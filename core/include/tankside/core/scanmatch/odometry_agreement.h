#pragma once
// Whether the scan matches and the odometry still agree as well as the odometry's own model
// says they must: the guard against a matcher that is steadily wrong.
//
// One match may be far from the odometry (the plausibility gate judges that); a bias of the
// scans (walls seen at grazing angles, a fan whose angles are slightly off) is small in every
// match and steady, and chains into degrees. Over the last `window` accepted matches, the
// disagreements d_i = x_match_i - x_odom_i (heading wrapped) are summed in their own body
// frames, and the sum is judged against the sum of the odometry model's covariances and the
// matches' own: D^T (sum C_odom + sum C_match)^-1 D, 3 degrees of freedom. An odometry as good
// as its model makes a steady disagreement beyond max_mahalanobis2 implausible: the scans are
// then the ones in error, and until the window agrees again the runner moves by the odometry
// alone (the estimate falls back to dead reckoning instead of following the scans away).

#include <deque>

#include <Eigen/Core>

#include "tankside/core/model/pose_increment.h"

namespace tankside::core {

struct ScanMatch;

struct OdometryAgreementOptions {
  // Accepted matches judged together; 0 turns the guard off.
  int window = 0;
  // The windowed statistic's limit (3 degrees of freedom; 21.1 is the 0.9999 quantile).
  double max_mahalanobis2 = 21.1;
  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

class OdometryAgreement {
 public:
  // Throws std::invalid_argument when the options are refused by check().
  explicit OdometryAgreement(OdometryAgreementOptions options);

  // Adds a match made from `odometry` (the model's increment and covariance); a refused
  // match is not counted.
  void add(const PoseIncrement& odometry, const ScanMatch& match);
  // The windowed statistic, 0 before the window is full.
  double mahalanobis2() const { return mahalanobis2_; }
  // True while the window's statistic is beyond its limit: the scans are not to be followed.
  bool disagrees() const;
  // How many times the guard has started refusing the scans.
  int trips() const { return trips_; }

 private:
  struct Sample {
    Eigen::Vector3d difference;
    Eigen::Matrix3d covariance;
  };
  OdometryAgreementOptions options_;
  std::deque<Sample> samples_;
  Eigen::Vector3d sum_difference_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_covariance_ = Eigen::Matrix3d::Zero();
  double mahalanobis2_ = 0.0;
  bool was_disagreeing_ = false;
  int trips_ = 0;
};

}  // namespace tankside::core
