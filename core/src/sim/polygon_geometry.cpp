#include "tankside/core/sim/polygon_geometry.h"

#include <algorithm>
#include <cmath>

namespace tankside::core {

namespace {

// Orientation of c relative to the directed line a -> b: +1 left, -1 right, 0 collinear
// (within a tolerance relative to the segment lengths, so shared vertices compare equal).
int orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double value = cross2(b - a, c - a);
  const double scale = (b - a).norm() * (c - a).norm();
  if (std::abs(value) <= 1e-12 * std::max(scale, 1e-300)) return 0;
  return value > 0.0 ? 1 : -1;
}

bool onSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return p.x() >= std::min(a.x(), b.x()) - 1e-12 && p.x() <= std::max(a.x(), b.x()) + 1e-12 &&
         p.y() >= std::min(a.y(), b.y()) - 1e-12 && p.y() <= std::max(a.y(), b.y()) + 1e-12;
}

}  // namespace

double signedArea(const Polygon2& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    twice += cross2(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return 0.5 * twice;
}

bool segmentsIntersect(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                       const Eigen::Vector2d& b0, const Eigen::Vector2d& b1) {
  const int o1 = orientation(a0, a1, b0);
  const int o2 = orientation(a0, a1, b1);
  const int o3 = orientation(b0, b1, a0);
  const int o4 = orientation(b0, b1, a1);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && onSegment(a0, a1, b0)) return true;
  if (o2 == 0 && onSegment(a0, a1, b1)) return true;
  if (o3 == 0 && onSegment(b0, b1, a0)) return true;
  if (o4 == 0 && onSegment(b0, b1, a1)) return true;
  return false;
}

std::optional<std::pair<std::size_t, std::size_t>> firstSelfIntersection(const Polygon2& polygon) {
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a0 = polygon[i];
    const Eigen::Vector2d& a1 = polygon[(i + 1) % n];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Eigen::Vector2d& b0 = polygon[j];
      const Eigen::Vector2d& b1 = polygon[(j + 1) % n];
      const bool neighbours = (j == i + 1) || (i == 0 && j == n - 1);
      if (!neighbours) {
        if (segmentsIntersect(a0, a1, b0, b1)) return std::make_pair(i, j);
        continue;
      }
      // Neighbours share one vertex; they are only wrong when they fold back onto each
      // other (collinear and pointing in opposite directions).
      const Eigen::Vector2d shared = (j == i + 1) ? a1 : a0;
      const Eigen::Vector2d da = ((j == i + 1) ? a0 : a1) - shared;
      const Eigen::Vector2d db = ((j == i + 1) ? b1 : b0) - shared;
      if (std::abs(cross2(da, db)) <= 1e-12 * da.norm() * db.norm() && da.dot(db) > 0.0) {
        return std::make_pair(i, j);
      }
    }
  }
  return std::nullopt;
}

bool polygonsIntersect(const Polygon2& a, const Polygon2& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (segmentsIntersect(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
    }
  }
  return false;
}

bool pointInPolygon(const Polygon2& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace tankside::core
