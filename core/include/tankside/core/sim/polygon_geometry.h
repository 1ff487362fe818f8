#pragma once
// Small planar geometry helpers for tank outlines: polygons are vertex lists in metres,
// implicitly closed (the last vertex connects back to the first).

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace tankside::core {

using Polygon2 = std::vector<Eigen::Vector2d>;

// Positive for counter-clockwise vertex order.
double signedArea(const Polygon2& polygon);

// True when segments [a0, a1] and [b0, b1] share at least one point (touching counts).
bool segmentsIntersect(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                       const Eigen::Vector2d& b0, const Eigen::Vector2d& b1);

// The first pair of edges (i, j), edge i running from vertex i to vertex i+1, that meet
// although they are not neighbours, or that overlap although they are; nullopt for a simple
// polygon.
std::optional<std::pair<std::size_t, std::size_t>> firstSelfIntersection(const Polygon2& polygon);

// True when any edge of `a` meets any edge of `b`.
bool polygonsIntersect(const Polygon2& a, const Polygon2& b);

// Even-odd rule; points exactly on an edge may go either way.
bool pointInPolygon(const Polygon2& polygon, const Eigen::Vector2d& p);

// Distance from p to the segment [a, b].
double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b);

// 2D cross product a.x * b.y - a.y * b.x.
inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace tankside::core
