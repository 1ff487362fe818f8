#pragma once
// The map of a mission as an inline SVG for the report: tank outline, tracks and landmarks
// with their 2-sigma ellipses, top-down, x right and y up.
//
// The drawing is in world metres: one group flips y (transform="scale(1,-1)") and every
// coordinate inside it is the world coordinate itself, so each track's polyline
// (data-track="LABEL") lists the track's points exactly as the trajectory CSV does (to
// 7 significant digits). Strokes are sized in world units for the drawing's pixel size.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/model/snapshot.h"

namespace tankside::core {

struct MapTrack {
  std::string label;   // "truth", "ekf", ...
  std::string colour;  // "#rrggbb"
  std::vector<Eigen::Vector2d> points_m;
};

struct MapDrawing {
  std::vector<std::vector<Eigen::Vector2d>> outline_m;  // closed polygons (walls, pillars)
  std::vector<MapTrack> tracks;
  std::vector<LandmarkEstimate> landmarks;         // the estimate's, with covariance
  std::vector<Eigen::Vector2d> true_landmarks_m;   // when the log has them
};

struct SvgMapOptions {
  int width_px = 720;
  int height_px = 560;
};

std::string svgMap(const MapDrawing& map, const SvgMapOptions& options = {});

}  // namespace tankside::core
