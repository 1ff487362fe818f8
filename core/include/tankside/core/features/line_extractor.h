#pragma once
// Lines in a 2D range scan by the seed paper's modified RANSAC (section 5.3): a draw picks
// ONE scan point at random and fits a line to every remaining point within a neighbourhood
// of it, instead of fitting random pairs, which on a sparse and noisy scan mostly joins
// points of different walls.
//
// Body frame (+x forward, +y left), metres and radians; lines in normal form (see line_fit.h).
// Deterministic: the same scan, options and seed give the same lines on every platform.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/features/line_fit.h"
#include "tankside/core/model/range_scan.h"
#include "tankside/core/model/snapshot.h"

namespace tankside::core {

// The in-class defaults are the rangefinder's (LineExtractorOptions::rangefinder()); the
// reasons for every number are in the parameter descriptions (feature_parameters.cpp).
struct LineExtractorOptions {
  // Radius (Euclidean, body frame) around the drawn point whose points seed the line.
  double neighbourhood_m = 0.4;
  // When > 0, the seed's neighbourhood is instead the readings within this many beams of it
  // in scan order: on a dense scanner the spacing of the points grows with range and
  // incidence, so a fixed radius holds enough points only on near walls.
  int neighbourhood_readings = 0;
  // A point belongs to a line when its orthogonal distance is at most this.
  double inlier_distance_m = 0.08;
  // Fewest points a line may have.
  int min_inliers = 4;
  // Share of the neighbourhood that must lie on its own fit: rejects seeds that straddle a
  // corner, whose fit is a diagonal through both walls.
  double min_neighbourhood_inlier_fraction = 0.7;
  // Neighbouring inliers farther apart than this (along the line) split it in two.
  double max_gap_m = 0.5;
  // Neighbouring inliers with more valid readings off the line between them (in scan order)
  // split it too: a solid wall does not let the beams in between pass or stop short.
  int max_skipped_readings = 0;
  // Shortest line kept (between its end points).
  double min_line_length_m = 0.2;
  // Draws that found a line, compared before the one with the most points is kept (1 keeps
  // the first found, as the seed paper does).
  int candidates_per_line = 6;
  // The search stops after this many draws in a row that gave no line.
  int max_failed_draws = 23;
  // Range sigma for readings whose sigma_m is 0, and the bearing sigma of every reading.
  double default_range_sigma_m = 0.04;
  double bearing_sigma_rad = 0.002;
  std::uint64_t random_seed = 1;

  // Defaults for the laser-line rangefinder (about 23 segments over 50-60 degrees) and for
  // dense planar laser scanners (180-361 beams).
  static LineExtractorOptions rangefinder();
  static LineExtractorOptions dense();

  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

struct ExtractedLine {
  LineFit fit;
  Eigen::Matrix2d covariance_alpha_r = Eigen::Matrix2d::Zero();
  // Ends: the extreme inliers projected onto the line, start before end along fit.direction().
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_m = Eigen::Vector2d::Zero();
  // Indices into RangeScan::readings, ordered along the line.
  std::vector<std::size_t> reading_indices;

  int inliers() const { return static_cast<int>(reading_indices.size()); }
  double lengthM() const { return (end_m - start_m).norm(); }
  LineFeature toFeature() const;
};

enum class LineSearchStop {
  kTooFewPoints,       // fewer unassigned points than min_inliers
  kAllSeedsTried,      // every unassigned point was drawn since the last line and gave none
  kTooManyFailedDraws  // max_failed_draws in a row
};

const char* lineSearchStopName(LineSearchStop stop);

// The outcome of one scan; finding no line is a normal outcome, not an error.
struct LineExtraction {
  std::vector<ExtractedLine> lines;
  std::size_t valid_points = 0;
  std::size_t unassigned_points = 0;
  int draws = 0;
  int failed_draws = 0;
  LineSearchStop stop = LineSearchStop::kTooFewPoints;
};

class LineExtractor {
 public:
  // Throws std::invalid_argument when the options are refused by check().
  explicit LineExtractor(LineExtractorOptions options);

  LineExtraction extract(const RangeScan& scan) const;
  const LineExtractorOptions& options() const { return options_; }

 private:
  LineExtractorOptions options_;
};

}  // namespace tankside::core
