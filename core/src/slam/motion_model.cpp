#include "tankside/core/slam/motion_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tankside/core/slam/slam_parameters.h"

namespace tankside::core {

namespace {

// Covariance of an increment from the motion it describes.
Eigen::Matrix3d incrementCovariance(double translation_m, double rotation_rad, double dt_s,
                                    const OdometryNoise& n) {
  const auto sq = [](double v) { return v * v; };
  const double dt = std::max(dt_s, 0.0);
  const double var_t = sq(n.translation_per_sqrt_m) * translation_m +
                       sq(n.translation_per_sqrt_rad) * rotation_rad + sq(n.translation_per_sqrt_s) * dt;
  const double var_r = sq(n.rotation_per_sqrt_rad) * rotation_rad + sq(n.rotation_per_sqrt_m) * translation_m +
                       sq(n.rotation_per_sqrt_s) * dt;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(0, 0) = var_t;
  cov(1, 1) = var_t;
  cov(2, 2) = var_r;
  return cov;
}

// The scale error's variance along the translation d: q^2 |d| (d / |d|)(d / |d|)^T.
Eigen::Matrix2d scaleCovariance(const Eigen::Vector2d& delta_m, const OdometryNoise& n) {
  const double length = delta_m.norm();
  if (length <= 0.0 || n.vo_scale_per_sqrt_m <= 0.0) return Eigen::Matrix2d::Zero();
  return (n.vo_scale_per_sqrt_m * n.vo_scale_per_sqrt_m / length) * (delta_m * delta_m.transpose());
}

}  // namespace

void OdometryNoise::check() const {
  const ParameterRegistry& specs = slamParameterCatalogue();
  requireParameterValue(specs, "motion.translation_per_sqrt_m", translation_per_sqrt_m);
  requireParameterValue(specs, "motion.translation_per_sqrt_rad", translation_per_sqrt_rad);
  requireParameterValue(specs, "motion.rotation_per_sqrt_rad", rotation_per_sqrt_rad);
  requireParameterValue(specs, "motion.rotation_per_sqrt_m", rotation_per_sqrt_m);
  requireParameterValue(specs, "motion.translation_per_sqrt_s", translation_per_sqrt_s);
  requireParameterValue(specs, "motion.rotation_per_sqrt_s", rotation_per_sqrt_s);
  requireParameterValue(specs, "motion.vo_scale_per_sqrt_m", vo_scale_per_sqrt_m);
}

PoseIncrement incrementFromDelta(const Pose2& delta, double dt_s, const OdometryNoise& noise) {
  return {delta, incrementCovariance(delta.translation().norm(), std::abs(delta.theta()), dt_s, noise)};
}

PoseIncrement incrementFromVelocity(double forward_mps, double yaw_rate_radps, double dt_s,
                                    const OdometryNoise& noise) {
  const double d = forward_mps * dt_s;
  const double phi = yaw_rate_radps * dt_s;
  // Chord of the arc: d * sin(phi)/phi forward, d * (1 - cos(phi))/phi to the side; the series
  // keeps it exact to double precision near phi = 0.
  double forward_factor = 0.0;
  double side_factor = 0.0;
  if (std::abs(phi) < 1e-4) {
    forward_factor = 1.0 - phi * phi / 6.0;
    side_factor = phi / 2.0 - phi * phi * phi / 24.0;
  } else {
    forward_factor = std::sin(phi) / phi;
    side_factor = (1.0 - std::cos(phi)) / phi;
  }
  const Pose2 delta(d * forward_factor, d * side_factor, phi);
  return {delta, incrementCovariance(std::abs(d), std::abs(phi), dt_s, noise)};
}

Eigen::Matrix3d velocityChangeCovariance(double from_forward_mps, double from_yaw_rate_radps,
                                         double to_forward_mps, double to_yaw_rate_radps,
                                         double timing_sigma_s) {
  const Eigen::Vector3d u =
      velocityChangeLagError(from_forward_mps, from_yaw_rate_radps, to_forward_mps, to_yaw_rate_radps);
  return (timing_sigma_s * timing_sigma_s) * (u * u.transpose());
}

Eigen::Vector3d velocityChangeLagError(double from_forward_mps, double from_yaw_rate_radps,
                                       double to_forward_mps, double to_yaw_rate_radps) {
  return {from_forward_mps - to_forward_mps, 0.0, from_yaw_rate_radps - to_yaw_rate_radps};
}

Eigen::Vector3d perturbationAtStart(const Pose2& first, const Eigen::Vector3d& e) {
  // first * E * first^-1 = (R1 p_e + (I - R(theta_e)) p1, theta_e); to first order
  // (I - R(theta_e)) p1 = theta_e * (p1.y, -p1.x).
  const double c = std::cos(first.theta());
  const double s = std::sin(first.theta());
  return {c * e.x() - s * e.y() + e.z() * first.y(), s * e.x() + c * e.y() - e.z() * first.x(), e.z()};
}

PoseIncrement incrementFromTranslation(const Eigen::Vector2d& delta_m,
                                       const Eigen::Matrix2d& covariance_m2, double dt_s,
                                       const OdometryNoise& noise) {
  PoseIncrement inc;
  inc.delta = Pose2(delta_m.x(), delta_m.y(), 0.0);
  const double travelled = delta_m.norm();
  inc.covariance = incrementCovariance(travelled, 0.0, dt_s, noise);
  if (!covariance_m2.isZero()) {
    // The source measured its own uncertainty: use it for the translation, with the scale's.
    inc.covariance.topLeftCorner<2, 2>() = covariance_m2 + scaleCovariance(delta_m, noise);
  }
  return inc;
}

PoseIncrement incrementFromVisualOdometry(const Eigen::Vector2d& delta_m,
                                          const Eigen::Matrix2d& covariance_m2, double rotation_rad,
                                          double rotation_variance_rad2, double dt_s,
                                          const OdometryNoise& noise) {
  Eigen::Matrix3d measured =
      incrementCovariance(delta_m.norm(), std::abs(rotation_rad), dt_s, noise);
  if (!covariance_m2.isZero()) measured.topLeftCorner<2, 2>() = covariance_m2 + scaleCovariance(delta_m, noise);
  if (rotation_variance_rad2 > 0.0) measured(2, 2) = rotation_variance_rad2;
  const double c = std::cos(rotation_rad);
  const double s = std::sin(rotation_rad);
  // (R(phi) delta, phi) and its Jacobian in (delta, phi).
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J.topLeftCorner<2, 2>() << c, -s, s, c;
  J(0, 2) = -s * delta_m.x() - c * delta_m.y();
  J(1, 2) = c * delta_m.x() - s * delta_m.y();
  PoseIncrement inc;
  inc.delta = Pose2(c * delta_m.x() - s * delta_m.y(), s * delta_m.x() + c * delta_m.y(), rotation_rad);
  inc.covariance = J * measured * J.transpose();
  inc.covariance = 0.5 * (inc.covariance + inc.covariance.transpose()).eval();
  return inc;
}

PoseIncrement composeIncrements(const PoseIncrement& first, const PoseIncrement& second) {
  Eigen::Matrix3d d_first;
  Eigen::Matrix3d d_second;
  PoseIncrement out;
  out.delta = first.delta.compose(second.delta, &d_first, &d_second);
  out.covariance = d_first * first.covariance * d_first.transpose() +
                   d_second * second.covariance * d_second.transpose();
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose()).eval();
  out.lag_error_per_s = first.lag_error_per_s + perturbationAtStart(first.delta, second.lag_error_per_s);
  return out;
}

Pose2 predictPose(const Pose2& world_from_body, const PoseIncrement& increment, Eigen::Matrix3d* G,
                  Eigen::Matrix3d* R) {
  Eigen::Matrix3d V;
  const Pose2 result = world_from_body.compose(increment.delta, G, &V);
  if (R != nullptr) *R = V * increment.covariance * V.transpose();
  return result;
}

Pose2 predictWithAbsoluteHeading(const Pose2& world_from_body, const Eigen::Vector2d& translation_m,
                                 const Eigen::Matrix2d& translation_covariance_m2,
                                 double heading_rad, double heading_sigma_rad, Eigen::Matrix3d* G,
                                 Eigen::Matrix3d* R) {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  const Eigen::Vector2d moved(c * translation_m.x() - s * translation_m.y(),
                              s * translation_m.x() + c * translation_m.y());
  if (G != nullptr) {
    *G << 1.0, 0.0, 0.0,  //
        0.0, 1.0, 0.0,    //
        0.0, 0.0, 0.0;
  }
  if (R != nullptr) {
    Eigen::Matrix3d V;
    V << c, -s, -s * translation_m.x() - c * translation_m.y(),  //
        s, c, c * translation_m.x() - s * translation_m.y(),     //
        0.0, 0.0, 1.0;
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    M.topLeftCorner<2, 2>() = translation_covariance_m2;
    M(2, 2) = heading_sigma_rad * heading_sigma_rad;
    *R = V * M * V.transpose();
  }
  return Pose2(world_from_body.x() + moved.x(), world_from_body.y() + moved.y(), heading_rad);
}

}  // namespace tankside::core
