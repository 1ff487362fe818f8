#pragma once
// Orthogonal (total least squares) line fit to 2D points, and the covariance of the fitted
// line propagated from the points' own covariances.
//
// Body frame, metres and radians. A line is in normal form: x cos(alpha) + y sin(alpha) = r,
// with r >= 0 (the normal points away from the sensor) and alpha wrapped to (-pi, pi].

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace tankside::core {

struct LineFit {
  double alpha_rad = 0.0;
  double r_m = 0.0;
  Eigen::Vector2d centroid_m = Eigen::Vector2d::Zero();
  double rms_residual_m = 0.0;

  Eigen::Vector2d normal() const;
  // Unit vector along the line (the normal turned a quarter counter-clockwise).
  Eigen::Vector2d direction() const;
  // Signed orthogonal distance of p from the line; positive on the far side from the origin.
  double signedDistance(const Eigen::Vector2d& p) const;
  // Foot of the perpendicular from p onto the line.
  Eigen::Vector2d project(const Eigen::Vector2d& p) const;
};

// The line minimising the sum of squared orthogonal distances (not y on x, so vertical and
// horizontal walls are treated alike). nullopt for fewer than two distinct points.
std::optional<LineFit> fitLine(const std::vector<Eigen::Vector2d>& points);

// Covariance of (alpha, r) of `fit`, which must be fitLine(points), given each point's 2x2
// covariance. First-order propagation through the optimality conditions of the fit, so it
// is exact to first order for any point covariances (range- or bearing-dominated alike).
Eigen::Matrix2d lineCovariance(const LineFit& fit, const std::vector<Eigen::Vector2d>& points,
                               const std::vector<Eigen::Matrix2d>& point_covariances);

// Cartesian covariance of the point at (range, bearing) with independent range and bearing
// errors of the given sigmas.
Eigen::Matrix2d polarPointCovariance(double range_m, double bearing_rad, double range_sigma_m,
                                     double bearing_sigma_rad);

}  // namespace tankside::core
