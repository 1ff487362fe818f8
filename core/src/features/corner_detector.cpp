#include "tankside/core/features/corner_detector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "tankside/core/features/feature_parameters.h"
#include "tankside/core/model/angle.h"

namespace tankside::core {

namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

const Eigen::Vector2d& fartherEnd(const ExtractedLine& line, const Eigen::Vector2d& p) {
  return (line.start_m - p).squaredNorm() > (line.end_m - p).squaredNorm() ? line.start_m
                                                                           : line.end_m;
}

double nearestEndDistance(const ExtractedLine& line, const Eigen::Vector2d& p) {
  return std::min((line.start_m - p).norm(), (line.end_m - p).norm());
}

}  // namespace

void CornerDetectorOptions::check() const { checkCornerRanges(*this); }

std::optional<Eigen::Vector2d> intersectLines(const LineFit& first, const LineFit& second,
                                              Eigen::Matrix2d* d_first, Eigen::Matrix2d* d_second) {
  Eigen::Matrix2d a;
  a.row(0) = first.normal().transpose();
  a.row(1) = second.normal().transpose();
  // det = sin(alpha2 - alpha1): below this the lines are within a micro-radian of parallel.
  if (std::abs(a.determinant()) < 1e-6) return std::nullopt;
  const Eigen::Matrix2d a_inv = a.inverse();
  const Eigen::Vector2d p = a_inv * Eigen::Vector2d(first.r_m, second.r_m);
  // From A p = r: moving r_i moves p by A^-1 e_i; turning line i by dalpha moves row i of A
  // by its direction t_i, so p moves by -A^-1 e_i (t_i . p) dalpha.
  if (d_first != nullptr) {
    d_first->col(0) = -a_inv.col(0) * first.direction().dot(p);
    d_first->col(1) = a_inv.col(0);
  }
  if (d_second != nullptr) {
    d_second->col(0) = -a_inv.col(1) * second.direction().dot(p);
    d_second->col(1) = a_inv.col(1);
  }
  return p;
}

Eigen::Vector2d rangeBearingOf(const Eigen::Vector2d& point_m, Eigen::Matrix2d* d_point) {
  const double range_sq = point_m.squaredNorm();
  const double range = std::sqrt(range_sq);
  if (d_point != nullptr) {
    *d_point << point_m.x() / range, point_m.y() / range, -point_m.y() / range_sq,
        point_m.x() / range_sq;
  }
  return {range, std::atan2(point_m.y(), point_m.x())};
}

CornerDetector::CornerDetector(CornerDetectorOptions options) : options_(options) {
  options_.check();
}

std::vector<DetectedCorner> CornerDetector::detect(const std::vector<ExtractedLine>& lines) const {
  std::vector<DetectedCorner> corners;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      const ExtractedLine& l1 = lines[i];
      const ExtractedLine& l2 = lines[j];
      const double turn = std::abs(wrapAngle(l1.fit.alpha_rad - l2.fit.alpha_rad));
      const double line_angle = std::min(turn, kPi - turn);
      if (line_angle < options_.min_corner_angle_rad) continue;
      Eigen::Matrix2d d1;
      Eigen::Matrix2d d2;
      const std::optional<Eigen::Vector2d> p = intersectLines(l1.fit, l2.fit, &d1, &d2);
      if (!p || p->norm() < 1e-6) continue;
      if (nearestEndDistance(l1, *p) > options_.corner_max_endpoint_distance_m ||
          nearestEndDistance(l2, *p) > options_.corner_max_endpoint_distance_m) {
        continue;
      }
      DetectedCorner corner;
      corner.first_line = static_cast<int>(i);
      corner.second_line = static_cast<int>(j);
      corner.covariance_m2 = d1 * l1.covariance_alpha_r * d1.transpose() +
                             d2 * l2.covariance_alpha_r * d2.transpose();
      Eigen::Matrix2d d_range_bearing;
      const Eigen::Vector2d rb = rangeBearingOf(*p, &d_range_bearing);
      CornerFeature& f = corner.feature;
      f.position_m = *p;
      f.range_m = rb.x();
      f.bearing_rad = rb.y();
      f.covariance_range_bearing = d_range_bearing * corner.covariance_m2 * d_range_bearing.transpose();
      f.covariance_range_bearing =
          0.5 * (f.covariance_range_bearing + f.covariance_range_bearing.transpose());
      const Eigen::Vector2d far1 = fartherEnd(l1, *p);
      const Eigen::Vector2d far2 = fartherEnd(l2, *p);
      const Eigen::Vector2d u1 = (far1 - *p).normalized();
      const Eigen::Vector2d u2 = (far2 - *p).normalized();
      f.angle_rad = std::acos(std::clamp(u1.dot(u2), -1.0, 1.0));
      // Concave when the corner and the sensor lie on opposite sides of the chord joining the
      // two far ends: the sensor looks into the corner.
      const Eigen::Vector2d chord = far2 - far1;
      const double side_corner = cross2(chord, *p - far1);
      const double side_sensor = cross2(chord, -far1);
      corner.shape = side_corner * side_sensor < 0.0 ? CornerShape::kConcave : CornerShape::kConvex;
      corners.push_back(corner);
    }
  }
  return corners;
}

}  // namespace tankside::core
