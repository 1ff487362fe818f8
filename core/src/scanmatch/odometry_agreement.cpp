#include "tankside/core/scanmatch/odometry_agreement.h"

#include <Eigen/Cholesky>

#include "tankside/core/model/angle.h"
#include "tankside/core/scanmatch/scan_match_parameters.h"
#include "tankside/core/scanmatch/scan_matcher.h"

namespace tankside::core {

void OdometryAgreementOptions::check() const {
  const ParameterRegistry& specs = scanMatchParameterCatalogue();
  requireParameterValue(specs, "scanmatch.agreement_window", window);
  requireParameterValue(specs, "scanmatch.agreement_max_mahalanobis2", max_mahalanobis2);
}

OdometryAgreement::OdometryAgreement(OdometryAgreementOptions options) : options_(options) { options_.check(); }

bool OdometryAgreement::disagrees() const {
  return options_.window > 0 && mahalanobis2_ > options_.max_mahalanobis2;
}

void OdometryAgreement::add(const PoseIncrement& odometry, const ScanMatch& match) {
  if (options_.window <= 0 || !match.matched()) return;
  Sample sample;
  sample.difference = match.increment.delta.vector() - odometry.delta.vector();
  sample.difference.z() = wrapAngle(sample.difference.z());
  sample.covariance = odometry.covariance + match.increment.covariance;
  samples_.push_back(sample);
  sum_difference_ += sample.difference;
  sum_covariance_ += sample.covariance;
  if (static_cast<int>(samples_.size()) > options_.window) {
    sum_difference_ -= samples_.front().difference;
    sum_covariance_ -= samples_.front().covariance;
    samples_.pop_front();
  }
  mahalanobis2_ = 0.0;
  if (static_cast<int>(samples_.size()) == options_.window) {
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(0.5 * (sum_covariance_ + sum_covariance_.transpose()));
    if (ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0.0).all()) {
      mahalanobis2_ = sum_difference_.dot(ldlt.solve(sum_difference_));
    }
  }
  const bool now = disagrees();
  if (now && !was_disagreeing_) ++trips_;
  was_disagreeing_ = now;
}

}  // namespace tankside::core
