#include "tankside/core/slam/particle_landmark.h"

#include <cmath>
#include <limits>

#include "tankside/core/model/angle.h"
#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::core {

LandmarkInnovation landmarkInnovation(const Pose2& world_from_body, const ParticleLandmark& landmark,
                                      const Observation& observation) {
  LandmarkInnovation out;
  const Eigen::Vector2d predicted = predictRangeBearing(world_from_body, landmark.mean_m, nullptr, &out.H);
  out.nu = rangeBearingInnovation(observation.range_bearing, predicted);
  out.S = out.H * landmark.covariance_m2 * out.H.transpose() + observation.covariance;
  out.S = 0.5 * (out.S + out.S.transpose());
  return out;
}

double innovationLogLikelihood(const LandmarkInnovation& innovation) {
  const Eigen::Matrix2d& S = innovation.S;
  const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  if (!(det > 0.0) || !(S(0, 0) > 0.0) || !std::isfinite(det)) return -std::numeric_limits<double>::infinity();
  const Eigen::Matrix2d inverse = (Eigen::Matrix2d() << S(1, 1), -S(0, 1), -S(1, 0), S(0, 0)).finished() / det;
  const double nis = innovation.nu.dot(inverse * innovation.nu);
  return -0.5 * nis - 0.5 * std::log(4.0 * kPi * kPi * det);
}

void updateLandmark(ParticleLandmark& landmark, const LandmarkInnovation& innovation, const Observation& observation) {
  const Eigen::Matrix2d& S = innovation.S;
  const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  const Eigen::Matrix2d S_inverse = (Eigen::Matrix2d() << S(1, 1), -S(0, 1), -S(1, 0), S(0, 0)).finished() / det;
  const Eigen::Matrix2d K = landmark.covariance_m2 * innovation.H.transpose() * S_inverse;  // eq. 44
  landmark.mean_m += K * innovation.nu;                                                     // eq. 45
  const Eigen::Matrix2d I_KH = Eigen::Matrix2d::Identity() - K * innovation.H;              // eq. 46
  const Eigen::Matrix2d P = I_KH * landmark.covariance_m2 * I_KH.transpose() + K * observation.covariance * K.transpose();
  landmark.covariance_m2 = 0.5 * (P + P.transpose());
}

ParticleLandmark initialiseLandmark(const Pose2& world_from_body, const Observation& observation) {
  ParticleLandmark landmark;
  Eigen::Matrix2d Fz;
  landmark.mean_m = landmarkFromRangeBearing(world_from_body, observation.range_bearing, nullptr, &Fz);  // eq. 54
  const Eigen::Matrix2d P = Fz * observation.covariance * Fz.transpose();                               // eq. 55
  landmark.covariance_m2 = 0.5 * (P + P.transpose());
  return landmark;
}

double largestEigenvalue(const Eigen::Matrix2d& m) {
  const double mean = 0.5 * (m(0, 0) + m(1, 1));
  const double half_difference = 0.5 * (m(0, 0) - m(1, 1));
  const double off = 0.5 * (m(0, 1) + m(1, 0));
  return mean + std::sqrt(half_difference * half_difference + off * off);
}

}  // namespace tankside::core
