#include "tankside/core/sim/scenario.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tankside::core {

namespace {

std::string describePoint(const Eigen::Vector2d& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

void checkRing(const Polygon2& ring, const std::string& what) {
  if (ring.size() < 3) {
    throw std::invalid_argument(what + " has " + std::to_string(ring.size()) +
                                " vertices; a closed wall needs at least 3");
  }
  for (const auto& v : ring) {
    if (!v.allFinite()) throw std::invalid_argument(what + " has a vertex that is not finite");
  }
  if (const auto crossing = firstSelfIntersection(ring)) {
    throw std::invalid_argument(what + " intersects itself: edge " +
                                std::to_string(crossing->first + 1) + " crosses edge " +
                                std::to_string(crossing->second + 1));
  }
  if (std::abs(signedArea(ring)) < 1e-6) {
    throw std::invalid_argument(what + " encloses no area");
  }
}

}  // namespace

bool isInOpenWater(const Scenario& scenario, const Eigen::Vector2d& p) {
  if (!pointInPolygon(scenario.walls_m, p)) return false;
  for (const auto& pillar : scenario.pillars_m) {
    if (pointInPolygon(pillar, p)) return false;
  }
  return true;
}

void Scenario::check() const {
  const std::string who = "scenario '" + name + "': ";
  checkRing(walls_m, who + "the wall");
  for (std::size_t i = 0; i < pillars_m.size(); ++i) {
    const std::string what = who + "pillar " + std::to_string(i + 1);
    checkRing(pillars_m[i], what);
    if (polygonsIntersect(pillars_m[i], walls_m) || !pointInPolygon(walls_m, pillars_m[i][0])) {
      throw std::invalid_argument(what + " is not entirely inside the wall");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (polygonsIntersect(pillars_m[i], pillars_m[j]) ||
          pointInPolygon(pillars_m[j], pillars_m[i][0]) ||
          pointInPolygon(pillars_m[i], pillars_m[j][0])) {
        throw std::invalid_argument(what + " overlaps pillar " + std::to_string(j + 1));
      }
    }
  }
  if (!isInOpenWater(*this, start.translation())) {
    throw std::invalid_argument(who + "the start " + describePoint(start.translation()) +
                                " is not in open water");
  }
  for (std::size_t i = 0; i < waypoints_m.size(); ++i) {
    if (!waypoints_m[i].allFinite() || !isInOpenWater(*this, waypoints_m[i])) {
      throw std::invalid_argument(who + "waypoint " + std::to_string(i + 1) + " " +
                                  describePoint(waypoints_m[i]) + " is not in open water");
    }
  }
  if (!(cruise_speed_mps > 0.0) || !std::isfinite(cruise_speed_mps)) {
    throw std::invalid_argument(who + "cruise_speed_mps must be positive");
  }
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument(who + "duration_s must be positive");
  }
}

}  // namespace tankside::core
