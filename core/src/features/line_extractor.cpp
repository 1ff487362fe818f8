#include "tankside/core/features/line_extractor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "tankside/core/features/feature_parameters.h"

namespace tankside::core {

namespace {

// The scan's valid readings as body-frame points with their covariances, indexed like the
// readings (entries of invalid readings are unused).
struct ScanPoints {
  std::vector<Eigen::Vector2d> xy;
  std::vector<Eigen::Matrix2d> covariance;
  std::vector<std::size_t> valid;
  std::vector<int> valid_before;  // number of valid readings with a smaller index
};

ScanPoints scanPoints(const RangeScan& scan, const LineExtractorOptions& options) {
  ScanPoints points;
  points.xy.resize(scan.readings.size(), Eigen::Vector2d::Zero());
  points.covariance.resize(scan.readings.size(), Eigen::Matrix2d::Zero());
  for (std::size_t i = 0; i < scan.readings.size(); ++i) {
    const RangeReading& reading = scan.readings[i];
    if (!reading.valid || !std::isfinite(reading.range_m) || !std::isfinite(reading.bearing_rad)) {
      continue;
    }
    const double sigma = reading.sigma_m > 0.0 ? reading.sigma_m : options.default_range_sigma_m;
    points.xy[i] = scan.pointOf(i);
    points.covariance[i] =
        polarPointCovariance(reading.range_m, reading.bearing_rad, sigma, options.bearing_sigma_rad);
    points.valid.push_back(i);
  }
  points.valid_before.assign(scan.readings.size() + 1, 0);
  for (std::size_t i : points.valid) points.valid_before[i + 1] = 1;
  for (std::size_t i = 0; i < scan.readings.size(); ++i) {
    points.valid_before[i + 1] += points.valid_before[i];
  }
  return points;
}

std::vector<Eigen::Vector2d> gather(const ScanPoints& points, const std::vector<std::size_t>& ids) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(ids.size());
  for (std::size_t i : ids) out.push_back(points.xy[i]);
  return out;
}

// True when more than max_skipped valid readings lie between readings a and b in scan order.
bool skipsTooMany(const ScanPoints& points, std::size_t a, std::size_t b, int max_skipped) {
  const std::size_t lo = std::min(a, b);
  const std::size_t hi = std::max(a, b);
  return points.valid_before[hi] - points.valid_before[lo + 1] > max_skipped;
}

// Splits `ids` (points near `fit`) into runs along the line with no gap above max_gap_m and
// no more than max_skipped_readings between neighbours, and returns the run nearest to
// `anchor` along the line.
std::vector<std::size_t> runNear(const LineFit& fit, std::vector<std::size_t> ids,
                                 const ScanPoints& points, const Eigen::Vector2d& anchor,
                                 const LineExtractorOptions& options) {
  const Eigen::Vector2d dir = fit.direction();
  std::sort(ids.begin(), ids.end(), [&](std::size_t a, std::size_t b) {
    return dir.dot(points.xy[a]) < dir.dot(points.xy[b]);
  });
  const double t_anchor = dir.dot(anchor);
  std::vector<std::size_t> best;
  double best_offset = std::numeric_limits<double>::infinity();
  std::size_t begin = 0;
  for (std::size_t k = 1; k <= ids.size(); ++k) {
    const bool run_ends =
        k == ids.size() ||
        dir.dot(points.xy[ids[k]]) - dir.dot(points.xy[ids[k - 1]]) > options.max_gap_m ||
        skipsTooMany(points, ids[k - 1], ids[k], options.max_skipped_readings);
    if (!run_ends) continue;
    const double t_first = dir.dot(points.xy[ids[begin]]);
    const double t_last = dir.dot(points.xy[ids[k - 1]]);
    const double offset = std::max({0.0, t_first - t_anchor, t_anchor - t_last});
    if (offset < best_offset) {
      best_offset = offset;
      best.assign(ids.begin() + static_cast<std::ptrdiff_t>(begin),
                  ids.begin() + static_cast<std::ptrdiff_t>(k));
    }
    begin = k;
  }
  return best;
}

// A finished line on `ids`, or nullopt when it is too small or too short.
std::optional<ExtractedLine> makeLine(std::vector<std::size_t> ids, const ScanPoints& points,
                                      const LineExtractorOptions& options) {
  if (static_cast<int>(ids.size()) < options.min_inliers) return std::nullopt;
  const std::vector<Eigen::Vector2d> xy = gather(points, ids);
  const std::optional<LineFit> fit = fitLine(xy);
  if (!fit) return std::nullopt;
  ExtractedLine line;
  line.fit = *fit;
  const Eigen::Vector2d dir = fit->direction();
  std::sort(ids.begin(), ids.end(), [&](std::size_t a, std::size_t b) {
    return dir.dot(points.xy[a]) < dir.dot(points.xy[b]);
  });
  line.start_m = fit->project(points.xy[ids.front()]);
  line.end_m = fit->project(points.xy[ids.back()]);
  if (line.lengthM() < options.min_line_length_m) return std::nullopt;
  std::vector<Eigen::Matrix2d> covariances;
  covariances.reserve(ids.size());
  for (std::size_t i : ids) covariances.push_back(points.covariance[i]);
  line.covariance_alpha_r = lineCovariance(*fit, xy, covariances);
  line.reading_indices = std::move(ids);
  return line;
}

// Refits per draw at most; two or three suffice on real walls.
constexpr int kMaxRefits = 6;

class LineSearch {
 public:
  LineSearch(const LineExtractorOptions& options, const ScanPoints& points)
      : options_(options), points_(points), available_(points.xy.size(), false),
        tried_(points.xy.size(), false), rng_(options.random_seed) {
    for (std::size_t i : points.valid) available_[i] = true;
  }

  LineExtraction run() {
    LineExtraction result;
    result.valid_points = points_.valid.size();
    int failed_in_a_row = 0;
    while (true) {
      std::vector<std::size_t> remaining;
      std::vector<std::size_t> untried;
      for (std::size_t i : points_.valid) {
        if (!available_[i]) continue;
        remaining.push_back(i);
        if (!tried_[i]) untried.push_back(i);
      }
      if (static_cast<int>(remaining.size()) < options_.min_inliers) {
        result.stop = LineSearchStop::kTooFewPoints;
        break;
      }
      if (untried.empty()) {
        result.stop = LineSearchStop::kAllSeedsTried;
        break;
      }
      if (failed_in_a_row >= options_.max_failed_draws) {
        result.stop = LineSearchStop::kTooManyFailedDraws;
        break;
      }
      // Several draws compete and the line with the most points wins: a seed near a corner
      // can pass the neighbourhood test with a short diagonal across both walls, and
      // accepting it first would take the corner's points from the two real walls.
      std::optional<ExtractedLine> best;
      int successes = 0;
      while (!untried.empty() && successes < options_.candidates_per_line &&
             failed_in_a_row < options_.max_failed_draws) {
        // Not std::uniform_int_distribution: its output is implementation-defined, and a
        // replay must give the same lines whichever standard library built it.
        const std::size_t pick = rng_() % untried.size();
        const std::size_t seed = untried[pick];
        untried[pick] = untried.back();
        untried.pop_back();
        ++result.draws;
        std::optional<ExtractedLine> line = draw(seed, remaining);
        if (!line) {
          tried_[seed] = true;
          ++result.failed_draws;
          ++failed_in_a_row;
          continue;
        }
        ++successes;
        if (!best || line->inliers() > best->inliers() ||
            (line->inliers() == best->inliers() &&
             line->fit.rms_residual_m < best->fit.rms_residual_m)) {
          best = std::move(line);
        }
      }
      if (!best) continue;
      for (std::size_t i : best->reading_indices) available_[i] = false;
      // The pool changed, so a seed that failed before may succeed now.
      std::fill(tried_.begin(), tried_.end(), false);
      failed_in_a_row = 0;
      result.lines.push_back(std::move(*best));
    }
    return result;
  }

  std::optional<ExtractedLine> draw(std::size_t seed, const std::vector<std::size_t>& remaining) {
    const Eigen::Vector2d& centre = points_.xy[seed];
    std::vector<std::size_t> hood;
    const auto window = static_cast<std::size_t>(options_.neighbourhood_readings);
    for (std::size_t i : remaining) {
      const bool near = window > 0
                            ? (i > seed ? i - seed : seed - i) <= window
                            : (points_.xy[i] - centre).norm() <= options_.neighbourhood_m;
      if (near) hood.push_back(i);
    }
    // A wall is locally dense: a seed whose neighbourhood cannot hold a line by itself is a
    // stray return (and three points are the fewest that can disagree with their fit).
    if (static_cast<int>(hood.size()) < options_.min_inliers) return std::nullopt;
    std::optional<LineFit> fit = fitLine(gather(points_, hood));
    if (!fit) return std::nullopt;
    // Is point i within the inlier distance of `line`? Its normal computed once for all points.
    const auto onLine = [&](const LineFit& line) {
      return [&, normal = line.normal(), r_m = line.r_m](std::size_t i) {
        return std::abs(normal.dot(points_.xy[i]) - r_m) <= options_.inlier_distance_m;
      };
    };
    const auto on_line = std::count_if(hood.begin(), hood.end(), onLine(*fit));
    if (static_cast<double>(on_line) <
        options_.min_neighbourhood_inlier_fraction * static_cast<double>(hood.size())) {
      return std::nullopt;
    }
    // Grow to every remaining point on the line, keep the contiguous stretch around the seed,
    // refit, until the stretch stops changing: a seed near a wall's end starts from a fit
    // tilted by the neighbouring wall, and only the refits bring back that end's points.
    std::vector<std::size_t> run;
    for (int pass = 0; pass < kMaxRefits; ++pass) {
      std::vector<std::size_t> inliers;
      const auto near_fit = onLine(*fit);
      for (std::size_t i : remaining) {
        if (near_fit(i)) inliers.push_back(i);
      }
      std::vector<std::size_t> grown = runNear(*fit, std::move(inliers), points_, centre, options_);
      if (static_cast<int>(grown.size()) < options_.min_inliers) return std::nullopt;
      const bool settled = grown == run;
      run = std::move(grown);
      if (settled) break;
      fit = fitLine(gather(points_, run));
      if (!fit) return std::nullopt;
    }
    return makeLine(std::move(run), points_, options_);
  }

  const LineExtractorOptions& options_;
  const ScanPoints& points_;
  std::vector<bool> available_;
  std::vector<bool> tried_;
  std::mt19937_64 rng_;
};

// A point near a corner lies within the inlier band of both walls and goes to whichever was
// found first. Where the noise is comparable to the point spacing it is often on the wrong
// wall, and a wrong point at the end of a line biases the corner far beyond what the line's
// covariance admits. So a point in the band of two lines (each reaching it within max_gap_m
// of its extent) is taken from both: ambiguous, it says little about either wall.
bool reaches(const ExtractedLine& line, const Eigen::Vector2d& p,
             const LineExtractorOptions& options) {
  if (std::abs(line.fit.signedDistance(p)) > options.inlier_distance_m) return false;
  const Eigen::Vector2d dir = line.fit.direction();
  const double t = dir.dot(p);
  return t >= dir.dot(line.start_m) - options.max_gap_m && t <= dir.dot(line.end_m) + options.max_gap_m;
}

std::vector<ExtractedLine> dropAmbiguousPoints(std::vector<ExtractedLine> lines,
                                               const ScanPoints& points,
                                               const LineExtractorOptions& options) {
  if (lines.size() < 2) return lines;
  std::vector<std::vector<std::size_t>> kept(lines.size());
  bool dropped = false;
  for (std::size_t a = 0; a < lines.size(); ++a) {
    for (std::size_t i : lines[a].reading_indices) {
      bool ambiguous = false;
      for (std::size_t b = 0; b < lines.size() && !ambiguous; ++b) {
        ambiguous = b != a && reaches(lines[b], points.xy[i], options);
      }
      if (ambiguous) {
        dropped = true;
      } else {
        kept[a].push_back(i);
      }
    }
  }
  if (!dropped) return lines;
  std::vector<ExtractedLine> rebuilt;
  for (auto& ids : kept) {
    if (std::optional<ExtractedLine> line = makeLine(std::move(ids), points, options)) {
      rebuilt.push_back(std::move(*line));
    }
  }
  return rebuilt;
}

void requireOption(bool ok, const std::string& name, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument("line extractor option " + name + " = " + std::to_string(value) +
                                ": " + rule);
  }
}

}  // namespace

LineFeature ExtractedLine::toFeature() const {
  LineFeature feature;
  feature.start_m = start_m;
  feature.end_m = end_m;
  feature.inliers = inliers();
  return feature;
}

const char* lineSearchStopName(LineSearchStop stop) {
  switch (stop) {
    case LineSearchStop::kTooFewPoints:
      return "too_few_points";
    case LineSearchStop::kAllSeedsTried:
      return "all_seeds_tried";
    case LineSearchStop::kTooManyFailedDraws:
      return "too_many_failed_draws";
  }
  return "unknown";
}

void LineExtractorOptions::check() const {
  checkLineRanges(*this);
  requireOption(inlier_distance_m < neighbourhood_m, "inlier_distance_m", inlier_distance_m,
                "must be smaller than neighbourhood_m");
}

LineExtractor::LineExtractor(LineExtractorOptions options) : options_(options) { options_.check(); }

LineExtraction LineExtractor::extract(const RangeScan& scan) const {
  const ScanPoints points = scanPoints(scan, options_);
  LineExtraction result = LineSearch(options_, points).run();
  result.lines = dropAmbiguousPoints(std::move(result.lines), points, options_);
  // Right to left across the scan, so that the order does not depend on the draws.
  std::sort(result.lines.begin(), result.lines.end(),
            [](const ExtractedLine& a, const ExtractedLine& b) {
              const Eigen::Vector2d ma = a.start_m + a.end_m;
              const Eigen::Vector2d mb = b.start_m + b.end_m;
              return std::atan2(ma.y(), ma.x()) < std::atan2(mb.y(), mb.x());
            });
  std::size_t assigned = 0;
  for (const auto& line : result.lines) assigned += line.reading_indices.size();
  result.unassigned_points = result.valid_points - assigned;
  return result;
}

}  // namespace tankside::core
