#include "tankside/core/features/line_fit.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "tankside/core/model/angle.h"

namespace tankside::core {

Eigen::Vector2d LineFit::normal() const { return {std::cos(alpha_rad), std::sin(alpha_rad)}; }

Eigen::Vector2d LineFit::direction() const { return {-std::sin(alpha_rad), std::cos(alpha_rad)}; }

double LineFit::signedDistance(const Eigen::Vector2d& p) const { return normal().dot(p) - r_m; }

Eigen::Vector2d LineFit::project(const Eigen::Vector2d& p) const {
  return p - signedDistance(p) * normal();
}

std::optional<LineFit> fitLine(const std::vector<Eigen::Vector2d>& points) {
  if (points.size() < 2) return std::nullopt;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  double sxx = 0.0;
  double syy = 0.0;
  double sxy = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector2d d = p - centroid;
    sxx += d.x() * d.x();
    syy += d.y() * d.y();
    sxy += d.x() * d.y();
  }
  // All points (numerically) on top of each other: no direction to speak of.
  if (sxx + syy <= 1e-18) return std::nullopt;

  // The normal angle minimising n^T S n, in closed form instead of an eigen-solver: the
  // scatter matrix is 2x2 and this runs for every RANSAC draw.
  LineFit fit;
  fit.centroid_m = centroid;
  fit.alpha_rad = 0.5 * std::atan2(-2.0 * sxy, syy - sxx);
  fit.r_m = fit.normal().dot(centroid);
  if (fit.r_m < 0.0) {
    fit.r_m = -fit.r_m;
    fit.alpha_rad += kPi;
  }
  fit.alpha_rad = wrapAngle(fit.alpha_rad);
  double sum_sq = 0.0;
  for (const auto& p : points) sum_sq += std::pow(fit.signedDistance(p), 2);
  fit.rms_residual_m = std::sqrt(sum_sq / static_cast<double>(points.size()));
  return fit;
}

Eigen::Matrix2d lineCovariance(const LineFit& fit, const std::vector<Eigen::Vector2d>& points,
                               const std::vector<Eigen::Matrix2d>& point_covariances) {
  if (points.size() != point_covariances.size()) {
    throw std::invalid_argument("lineCovariance: " + std::to_string(points.size()) +
                                " points but " + std::to_string(point_covariances.size()) +
                                " covariances");
  }
  // The fit zeroes the gradient g(alpha, r; points) of E = sum d_i^2 / 2, d_i = n.p_i - r.
  // Implicit differentiation: d(alpha, r)/d(p_i) = -H^-1 dg/dp_i, H = dg/d(alpha, r).
  const Eigen::Vector2d n = fit.normal();
  const Eigen::Vector2d t = fit.direction();  // dn/dalpha
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
  for (const auto& p : points) {
    const double d = fit.signedDistance(p);
    const double tp = t.dot(p);
    h(0, 0) += tp * tp - d * (d + fit.r_m);
    h(0, 1) -= tp;
  }
  h(1, 0) = h(0, 1);
  h(1, 1) = static_cast<double>(points.size());
  const Eigen::Matrix2d h_inv = h.inverse();

  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& p = points[i];
    Eigen::Matrix2d dg_dp;
    dg_dp.row(0) = t.dot(p) * n.transpose() + fit.signedDistance(p) * t.transpose();
    dg_dp.row(1) = -n.transpose();
    const Eigen::Matrix2d j = -h_inv * dg_dp;
    covariance += j * point_covariances[i] * j.transpose();
  }
  return 0.5 * (covariance + covariance.transpose());
}

Eigen::Matrix2d polarPointCovariance(double range_m, double bearing_rad, double range_sigma_m,
                                     double bearing_sigma_rad) {
  const double c = std::cos(bearing_rad);
  const double s = std::sin(bearing_rad);
  Eigen::Matrix2d j;
  j << c, -range_m * s, s, range_m * c;
  const Eigen::Vector2d variances(range_sigma_m * range_sigma_m,
                                  bearing_sigma_rad * bearing_sigma_rad);
  return j * variances.asDiagonal() * j.transpose();
}

}  // namespace tankside::core
