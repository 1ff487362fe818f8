#pragma once
// The walls of a scenario prepared for ray casting, distance queries and landmark truth.
//
// World frame, metres. Every boundary (outer wall and pillars) is stored with the open water
// on its left, so each segment's normal points into the water. Arc length s runs along each
// boundary and is continuous across its vertices (it anchors the wall texture).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/sim/scenario.h"

namespace tankside::core {

struct WallSegment {
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  // unit, into the water
  double s_start_m = 0.0;  // arc length at start_m
  double length_m = 0.0;
  int boundary = 0;  // 0: the outer wall; i: pillar i
};

struct RayHit {
  double distance_m = 0.0;  // along the (unit) ray direction
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();
  double s_m = 0.0;           // arc length of the hit point along its boundary
  double cos_incidence = 1.0;  // between the reversed ray and the wall normal, in [0, 1]
  int segment = -1;
};

// A place where two walls meet. Seen from the water, a concave corner is an inside corner
// (a room's corner, open angle < 180 degrees) and a convex one sticks out towards the
// vehicle (a pillar's corner, open angle > 180 degrees).
enum class CornerKind { kConcave, kConvex };

struct CornerLandmark {
  int id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  CornerKind kind = CornerKind::kConcave;
  double open_angle_rad = 0.0;  // the angle of open water between the two walls
  int boundary = 0;
};

const char* cornerKindName(CornerKind kind);

class TankGeometry {
 public:
  // Throws std::invalid_argument when the scenario fails Scenario::check().
  explicit TankGeometry(const Scenario& scenario);

  // The nearest wall along origin + t * direction, 0 < t <= max_distance_m; direction must be
  // a unit vector.
  std::optional<RayHit> castRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                                double max_distance_m) const;

  double distanceToWalls(const Eigen::Vector2d& p) const;
  bool isInOpenWater(const Eigen::Vector2d& p) const;

  const std::vector<WallSegment>& segments() const { return segments_; }
  // Ids: the outer wall's vertices first in its stored order, then each pillar's.
  const std::vector<CornerLandmark>& corners() const { return corners_; }
  Eigen::Vector2d boundsMin() const { return bounds_min_; }
  Eigen::Vector2d boundsMax() const { return bounds_max_; }

 private:
  void addBoundary(Polygon2 ring, int boundary, bool water_inside);

  Scenario scenario_;
  std::vector<WallSegment> segments_;
  std::vector<CornerLandmark> corners_;
  Eigen::Vector2d bounds_min_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d bounds_max_ = Eigen::Vector2d::Zero();
};

}  // namespace tankside::core
