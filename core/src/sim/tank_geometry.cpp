#include "tankside/core/sim/tank_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tankside/core/model/angle.h"

namespace tankside::core {

const char* cornerKindName(CornerKind kind) {
  return kind == CornerKind::kConcave ? "concave" : "convex";
}

TankGeometry::TankGeometry(const Scenario& scenario) : scenario_(scenario) {
  scenario_.check();
  addBoundary(scenario_.walls_m, 0, true);
  for (std::size_t i = 0; i < scenario_.pillars_m.size(); ++i) {
    addBoundary(scenario_.pillars_m[i], static_cast<int>(i) + 1, false);
  }
  bounds_min_ = bounds_max_ = scenario_.walls_m.front();
  for (const auto& v : scenario_.walls_m) {
    bounds_min_ = bounds_min_.cwiseMin(v);
    bounds_max_ = bounds_max_.cwiseMax(v);
  }
}

void TankGeometry::addBoundary(Polygon2 ring, int boundary, bool water_inside) {
  // Water on the left: counter-clockwise for the outer wall, clockwise for a pillar.
  const bool ccw = signedArea(ring) > 0.0;
  if (ccw != water_inside) std::reverse(ring.begin(), ring.end());
  const std::size_t n = ring.size();
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    WallSegment seg;
    seg.start_m = ring[i];
    seg.end_m = ring[(i + 1) % n];
    const Eigen::Vector2d d = seg.end_m - seg.start_m;
    seg.length_m = d.norm();
    seg.normal = Eigen::Vector2d(-d.y(), d.x()) / seg.length_m;
    seg.s_start_m = s;
    seg.boundary = boundary;
    s += seg.length_m;
    segments_.push_back(seg);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d in = ring[i] - ring[(i + n - 1) % n];
    const Eigen::Vector2d out = ring[(i + 1) % n] - ring[i];
    const double turn = std::atan2(cross2(in, out), in.dot(out));  // + left
    CornerLandmark corner;
    corner.id = static_cast<int>(corners_.size());
    corner.position_m = ring[i];
    corner.open_angle_rad = kPi - turn;
    corner.kind = turn > 0.0 ? CornerKind::kConcave : CornerKind::kConvex;
    corner.boundary = boundary;
    corners_.push_back(corner);
  }
}

std::optional<RayHit> TankGeometry::castRay(const Eigen::Vector2d& origin,
                                            const Eigen::Vector2d& direction,
                                            double max_distance_m) const {
  std::optional<RayHit> best;
  double best_t = max_distance_m;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const WallSegment& seg = segments_[i];
    const Eigen::Vector2d e = seg.end_m - seg.start_m;
    const double denom = cross2(direction, e);
    if (std::abs(denom) < 1e-15) continue;  // parallel: grazing rays see the next wall
    const Eigen::Vector2d w = seg.start_m - origin;
    const double t = cross2(w, e) / denom;
    const double along = cross2(w, direction) / denom;
    if (t <= 1e-9 || t > best_t || along < 0.0 || along > 1.0) continue;
    best_t = t;
    RayHit hit;
    hit.distance_m = t;
    hit.point_m = origin + t * direction;
    hit.s_m = seg.s_start_m + along * seg.length_m;
    hit.cos_incidence = std::clamp(-direction.dot(seg.normal), 0.0, 1.0);
    hit.segment = static_cast<int>(i);
    best = hit;
  }
  return best;
}

double TankGeometry::distanceToWalls(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const WallSegment& seg : segments_) {
    best = std::min(best, distanceToSegment(p, seg.start_m, seg.end_m));
  }
  return best;
}

bool TankGeometry::isInOpenWater(const Eigen::Vector2d& p) const {
  return core::isInOpenWater(scenario_, p);
}

}  // namespace tankside::core
