#pragma once
// Corners from pairs of scan lines (seed paper section 5.3): two lines meeting at more than a
// minimum angle, whose intersection lies near an end of both segments, make a corner. Each
// corner is a range-bearing observation whose covariance is propagated from the two lines'
// (alpha, r) covariances.
//
// Body frame (+x forward, +y left), metres and radians; bearing counter-clockwise from +x.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/features/line_extractor.h"
#include "tankside/core/model/snapshot.h"

namespace tankside::core {

struct CornerDetectorOptions {
  // Smallest angle between the two lines (0 to pi/2). Below it the intersection is poorly
  // conditioned and the "corner" is more likely one bent wall.
  double min_corner_angle_rad = 0.785;
  // The intersection must lie within this distance of an end point of each segment, so that
  // two walls which would only meet far outside the view make no corner.
  double corner_max_endpoint_distance_m = 0.3;

  static CornerDetectorOptions rangefinder();
  static CornerDetectorOptions dense();

  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

// Seen from the sensor: concave is the inside of a room corner, convex a corner pointing at
// the sensor (a pillar, a doorway jamb).
enum class CornerShape { kConcave, kConvex };

struct DetectedCorner {
  // Range, bearing and their covariance, position and the interior angle between the two
  // segments (pi/2 for a square room corner); associated_landmark is left at -1.
  CornerFeature feature;
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();  // of feature.position_m
  CornerShape shape = CornerShape::kConcave;
  int first_line = -1;  // indices into the lines given to detect()
  int second_line = -1;
};

class CornerDetector {
 public:
  // Throws std::invalid_argument when the options are refused by check().
  explicit CornerDetector(CornerDetectorOptions options);

  // The two lines of a corner are fitted to disjoint points, so their errors are taken as
  // independent.
  std::vector<DetectedCorner> detect(const std::vector<ExtractedLine>& lines) const;
  const CornerDetectorOptions& options() const { return options_; }

 private:
  CornerDetectorOptions options_;
};

// Intersection of the lines (alpha1, r1) and (alpha2, r2); nullopt when they are (nearly)
// parallel. d_first and d_second: 2x2 Jacobians of the point w.r.t. (alpha, r) of each line.
std::optional<Eigen::Vector2d> intersectLines(const LineFit& first, const LineFit& second,
                                              Eigen::Matrix2d* d_first = nullptr,
                                              Eigen::Matrix2d* d_second = nullptr);

// (range, bearing) of a body-frame point; d_point is the 2x2 Jacobian. The point must not be
// the origin.
Eigen::Vector2d rangeBearingOf(const Eigen::Vector2d& point_m, Eigen::Matrix2d* d_point = nullptr);

}  // namespace tankside::core
