#pragma once
// A simulated tank as data: vertical walls (an outer polygon and optional pillars) over a
// flat floor, the vehicle's start pose and the route it drives.
//
// World frame, metres and radians. Polygons are implicitly closed here (the file format
// repeats the first vertex at the end; see scenario_loader.h).

#include <string>
#include <vector>

#include "tankside/core/model/pose2.h"
#include "tankside/core/sim/polygon_geometry.h"

namespace tankside::core {

struct Scenario {
  std::string name;
  std::string description;
  Polygon2 walls_m;                  // the tank's outer wall, at least 3 vertices
  std::vector<Polygon2> pillars_m;   // solid obstacles inside it
  Pose2 start;                       // world_from_body at t = 0
  std::vector<Eigen::Vector2d> waypoints_m;  // driven in order from the start pose
  double cruise_speed_mps = 0.1;
  double duration_s = 120.0;         // how long a trial of this scenario runs by default
  bool tiled_floor = false;          // the floor is tiles (a pool), not poured concrete

  // Throws std::invalid_argument naming what is wrong: fewer than 3 vertices, a
  // self-intersecting wall, a pillar outside the walls or crossing a wall or another pillar,
  // a start or waypoint that is not in open water, a non-positive speed or duration.
  void check() const;
};

// True when p is inside the walls and outside every pillar.
bool isInOpenWater(const Scenario& scenario, const Eigen::Vector2d& p);

}  // namespace tankside::core
