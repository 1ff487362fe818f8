#pragma once
// The time series a reviewer plots and exports, computed from what a run leaves behind: each
// filter's trajectory rows (pose and covariance per step), the ground truth, the rangefinder's
// readings and the visual odometry's correlation scores. The station's plots, the CSV export
// and the mission report all draw from the same Plot values, so they cannot disagree.
//
// Seconds on the log's clock, metres, radians. A row is compared with the truth linearly
// interpolated at its time (interpolateTruth, as the metrics of trajectory_metrics.h do);
// rows outside the truth's span have no error.
//
// Bounds (each filter's own claim about itself):
//  - position: 2 sqrt(sxx + syy), twice the root-mean-square radius of the position
//    covariance, the value the Euclidean error stays under when the filter is consistent;
//  - heading: 2 sqrt(P_theta_theta);
//  - NEES e^T P^-1 e of the full pose (3 dof), with the chi-square interval that one
//    consistent run's NEES falls inside with the given probability.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/eval/trajectory_metrics.h"

namespace tankside::core {

struct TimeSeries {
  std::string label;  // "ekf", "ekf 2-sigma", "segment 3", ...
  std::vector<double> t_s;
  std::vector<double> value;
  bool bound = false;  // a bound or limit, drawn dashed
};

struct Plot {
  std::string key;      // "position_error", ...: file names, CSV, element ids
  std::string title;
  std::string y_label;  // with its unit
  std::vector<TimeSeries> series;
  std::string empty_reason;  // why the plot has no data (no truth, no laser frames), else empty
};

struct FilterTrack {
  std::string filter;  // "deadreckon", "ekf", "fastslam"
  std::vector<TrajectoryRow> rows;
};

// One forward frame's rangefinder result: a range per image segment, NaN where invalid.
struct LaserRangeSample {
  double t_s = 0.0;
  std::vector<double> range_m;
};

// One downward frame's match: the normalised cross-correlation peak and whether it was used.
struct VoScoreSample {
  double t_s = 0.0;
  double score = 0.0;
  bool valid = false;
};

struct ReviewData {
  std::vector<FilterTrack> tracks;
  std::vector<TruthSample> truth;  // sorted by time
  std::vector<LaserRangeSample> laser;
  std::vector<VoScoreSample> vo;
};

// One row's errors against the truth at its time; nullopt outside the truth's span.
struct PoseError {
  double position_m = 0.0;
  double position_bound_m = 0.0;
  double heading_rad = 0.0;  // truth minus estimate, wrapped to (-pi, pi]
  double heading_bound_rad = 0.0;
  std::optional<double> nees;  // empty when the covariance is not positive definite
};
std::optional<PoseError> poseError(const TrajectoryRow& row, const std::vector<TruthSample>& truth);

// The chi-square interval of one run's 3-dof NEES: [lower, upper] holds `probability` of it.
struct NeesInterval {
  double lower = 0.0;
  double upper = 0.0;
};
NeesInterval neesInterval(double probability);

// Each plot; a plot without data says why in empty_reason.
Plot positionErrorPlot(const ReviewData& data);
Plot headingErrorPlot(const ReviewData& data);
Plot neesPlot(const ReviewData& data, double probability = 0.95);
Plot laserRangePlot(const ReviewData& data);
Plot voScorePlot(const ReviewData& data);
// All five, in that order.
std::vector<Plot> reviewPlots(const ReviewData& data);

// The samples of `plot` with t_s in [t0_s, t1_s].
Plot clipPlot(const Plot& plot, double t0_s, double t1_s);
// The smallest and largest time over every series; nullopt for an empty plot.
std::optional<std::pair<double, double>> plotTimeSpan(const Plot& plot);

}  // namespace tankside::core
