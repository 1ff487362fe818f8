#include "tankside/core/review/review_series.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "tankside/core/model/angle.h"

namespace tankside::core {

namespace {

// The chi-square distribution function for 3 degrees of freedom, in closed form.
double chiSquare3Cdf(double x) {
  if (x <= 0.0) return 0.0;
  return std::erf(std::sqrt(0.5 * x)) - std::sqrt(2.0 * x / std::numbers::pi) * std::exp(-0.5 * x);
}

double chiSquare3Quantile(double probability) {
  double low = 0.0;
  double high = 100.0;  // the CDF there differs from 1 by less than 1e-20
  for (int i = 0; i < 200 && high - low > 1e-12; ++i) {
    const double mid = 0.5 * (low + high);
    (chiSquare3Cdf(mid) < probability ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

bool hasTruth(const ReviewData& data) { return !data.truth.empty(); }

std::string noTruthReason(const ReviewData& data) {
  if (!hasTruth(data)) return "the log has no ground truth: there is nothing to compare the estimate with";
  if (data.tracks.empty()) return "no filter ran over the log";
  return {};
}

// Appends to `series` the value of every row that `value_of` gives one for.
template <typename ValueOf>
TimeSeries rowSeries(const std::string& label, const FilterTrack& track,
                     const std::vector<TruthSample>& truth, ValueOf value_of, bool bound = false) {
  TimeSeries series;
  series.label = label;
  series.bound = bound;
  for (const TrajectoryRow& row : track.rows) {
    const auto error = poseError(row, truth);
    if (!error) continue;
    if (const std::optional<double> v = value_of(*error)) {
      series.t_s.push_back(row.t_s);
      series.value.push_back(*v);
    }
  }
  return series;
}

}  // namespace

std::optional<PoseError> poseError(const TrajectoryRow& row, const std::vector<TruthSample>& truth) {
  const auto true_pose = interpolateTruth(truth, row.t_s);
  if (!true_pose) return std::nullopt;
  PoseError error;
  const Eigen::Vector2d e = true_pose->translation() - row.world_from_body.translation();
  error.position_m = e.norm();
  error.heading_rad = wrapAngle(true_pose->theta() - row.world_from_body.theta());
  const Eigen::Matrix3d& p = row.covariance;
  error.position_bound_m = 2.0 * std::sqrt(std::max(0.0, p(0, 0) + p(1, 1)));
  error.heading_bound_rad = 2.0 * std::sqrt(std::max(0.0, p(2, 2)));
  // The same test as the metrics' nees_mean, so the plot and the table agree.
  const Eigen::LLT<Eigen::Matrix3d> llt(p);
  if (llt.info() == Eigen::Success && p.diagonal().minCoeff() > 1e-18) {
    const Eigen::Vector3d full(e.x(), e.y(), error.heading_rad);
    error.nees = full.dot(llt.solve(full));
  }
  return error;
}

NeesInterval neesInterval(double probability) {
  if (!(probability > 0.0 && probability < 1.0)) {
    throw std::invalid_argument("NEES interval: probability must be in (0, 1), got " +
                                std::to_string(probability));
  }
  const double tail = 0.5 * (1.0 - probability);
  return {chiSquare3Quantile(tail), chiSquare3Quantile(1.0 - tail)};
}

Plot positionErrorPlot(const ReviewData& data) {
  Plot plot{"position_error", "Position error against truth", "error (m)", {}, noTruthReason(data)};
  if (!plot.empty_reason.empty()) return plot;
  for (const FilterTrack& track : data.tracks) {
    plot.series.push_back(rowSeries(track.filter, track, data.truth,
                                    [](const PoseError& e) { return std::optional(e.position_m); }));
    plot.series.push_back(rowSeries(
        track.filter + " 2-sigma", track, data.truth,
        [](const PoseError& e) { return std::optional(e.position_bound_m); }, true));
  }
  return plot;
}

Plot headingErrorPlot(const ReviewData& data) {
  Plot plot{"heading_error", "Heading error against truth", "error (rad)", {}, noTruthReason(data)};
  if (!plot.empty_reason.empty()) return plot;
  for (const FilterTrack& track : data.tracks) {
    plot.series.push_back(rowSeries(track.filter, track, data.truth,
                                    [](const PoseError& e) { return std::optional(e.heading_rad); }));
    plot.series.push_back(rowSeries(
        track.filter + " +2-sigma", track, data.truth,
        [](const PoseError& e) { return std::optional(e.heading_bound_rad); }, true));
    plot.series.push_back(rowSeries(
        track.filter + " -2-sigma", track, data.truth,
        [](const PoseError& e) { return std::optional(-e.heading_bound_rad); }, true));
  }
  return plot;
}

Plot neesPlot(const ReviewData& data, double probability) {
  Plot plot{"nees", "Pose NEES (3 dof)", "NEES", {}, noTruthReason(data)};
  if (!plot.empty_reason.empty()) return plot;
  // The interval is drawn at the times of the longest series, so that any stretch of the
  // plot (the visible range, an export) carries it.
  std::vector<double> bound_t_s;
  for (const FilterTrack& track : data.tracks) {
    TimeSeries series = rowSeries(track.filter, track, data.truth, [](const PoseError& e) { return e.nees; });
    if (series.t_s.empty()) continue;  // dead reckoning without a covariance
    if (series.t_s.size() > bound_t_s.size()) bound_t_s = series.t_s;
    plot.series.push_back(std::move(series));
  }
  if (plot.series.empty()) {
    plot.empty_reason = "no filter gave a positive-definite pose covariance";
    return plot;
  }
  const NeesInterval interval = neesInterval(probability);
  const auto percent = std::to_string(static_cast<int>(std::lround(probability * 100.0)));
  plot.series.push_back({"chi-square " + percent + "% lower", bound_t_s,
                         std::vector<double>(bound_t_s.size(), interval.lower), true});
  plot.series.push_back({"chi-square " + percent + "% upper", bound_t_s,
                         std::vector<double>(bound_t_s.size(), interval.upper), true});
  return plot;
}

Plot laserRangePlot(const ReviewData& data) {
  Plot plot{"laser_range", "Laser range per segment", "range (m)", {}, {}};
  if (data.laser.empty()) {
    plot.empty_reason = "the log has no forward frames: the rangefinder gave no readings";
    return plot;
  }
  std::size_t segments = 0;
  for (const LaserRangeSample& s : data.laser) segments = std::max(segments, s.range_m.size());
  for (std::size_t k = 0; k < segments; ++k) {
    TimeSeries series;
    series.label = "segment " + std::to_string(k);
    for (const LaserRangeSample& s : data.laser) {
      if (k < s.range_m.size() && std::isfinite(s.range_m[k])) {
        series.t_s.push_back(s.t_s);
        series.value.push_back(s.range_m[k]);
      }
    }
    plot.series.push_back(std::move(series));
  }
  return plot;
}

Plot voScorePlot(const ReviewData& data) {
  Plot plot{"vo_score", "Visual odometry correlation score", "NCC peak", {}, {}};
  if (data.vo.empty()) {
    plot.empty_reason = "the log has no downward frames: the visual odometry matched nothing";
    return plot;
  }
  TimeSeries used{"used", {}, {}, false};
  TimeSeries refused{"refused", {}, {}, false};
  for (const VoScoreSample& s : data.vo) {
    TimeSeries& into = s.valid ? used : refused;
    into.t_s.push_back(s.t_s);
    into.value.push_back(s.score);
  }
  plot.series.push_back(std::move(used));
  plot.series.push_back(std::move(refused));
  return plot;
}

std::vector<Plot> reviewPlots(const ReviewData& data) {
  return {positionErrorPlot(data), headingErrorPlot(data), neesPlot(data), laserRangePlot(data),
          voScorePlot(data)};
}

Plot clipPlot(const Plot& plot, double t0_s, double t1_s) {
  Plot clipped = plot;
  for (TimeSeries& s : clipped.series) {
    TimeSeries kept{s.label, {}, {}, s.bound};
    for (std::size_t i = 0; i < s.t_s.size(); ++i) {
      if (s.t_s[i] >= t0_s && s.t_s[i] <= t1_s) {
        kept.t_s.push_back(s.t_s[i]);
        kept.value.push_back(s.value[i]);
      }
    }
    s = std::move(kept);
  }
  return clipped;
}

std::optional<std::pair<double, double>> plotTimeSpan(const Plot& plot) {
  std::optional<std::pair<double, double>> span;
  for (const TimeSeries& s : plot.series) {
    if (s.t_s.empty()) continue;
    const auto [lo, hi] = std::minmax_element(s.t_s.begin(), s.t_s.end());
    if (!span) span = std::pair(*lo, *hi);
    span->first = std::min(span->first, *lo);
    span->second = std::max(span->second, *hi);
  }
  return span;
}

}  // namespace tankside::core
