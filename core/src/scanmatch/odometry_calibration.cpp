#include "tankside/core/scanmatch/odometry_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "tankside/core/model/angle.h"
#include "tankside/core/scanmatch/scan_matcher.h"

namespace tankside::core {

namespace {

// Each disagreement is scored with a Gaussian whose squared Mahalanobis distance is capped at
// the 0.999 chi-square quantile (1 and 2 degrees of freedom): a bad match counts as one far
// sample, not as a reason to widen the odometry. (A Student-t of 4 degrees of freedom, tried
// first, gave scales 35-50 % off on Gaussian disagreements, either way depending on its scale.)
constexpr double kCap1 = 10.83;
constexpr double kCap2 = 13.82;
// Directions with less than this share of the data's strongest information count as unknown.
constexpr double kInformationFloor = 1e-9;

double median(std::vector<double>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The scale (of k^2) in [lo, hi] with the largest log-likelihood: a log grid, then a golden
// section around its best point.
template <typename LogLikelihood>
double bestScale2(double lo, double hi, const LogLikelihood& logLikelihood) {
  const double a = std::log(lo);
  const double b = std::log(hi);
  constexpr int kGrid = 48;
  int best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kGrid; ++i) {
    const double value = logLikelihood(std::exp(a + (b - a) * i / kGrid));
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  double left = a + (b - a) * std::max(0, best - 1) / kGrid;
  double right = a + (b - a) * std::min(kGrid, best + 1) / kGrid;
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = right - ratio * (right - left);
  double x2 = left + ratio * (right - left);
  double f1 = logLikelihood(std::exp(x1));
  double f2 = logLikelihood(std::exp(x2));
  for (int i = 0; i < 24; ++i) {
    if (f1 > f2) {
      right = x2;
      x2 = x1;
      f2 = f1;
      x1 = right - ratio * (right - left);
      f1 = logLikelihood(std::exp(x1));
    } else {
      left = x1;
      x1 = x2;
      f1 = f2;
      x2 = left + ratio * (right - left);
      f2 = logLikelihood(std::exp(x2));
    }
  }
  return std::exp(0.5 * (left + right));
}

}  // namespace

void OdometryCalibrationOptions::check() const {
  if (window < 1) throw std::invalid_argument("odometry calibration window = " + std::to_string(window) + ": must be >= 1");
  if (min_samples < 1 || min_samples > window) {
    throw std::invalid_argument("odometry calibration min_samples = " + std::to_string(min_samples) +
                                ": must be in [1, window]");
  }
  if (!(std::isfinite(min_scale) && min_scale > 0.0 && min_scale <= 1.0)) {
    throw std::invalid_argument("odometry calibration min_scale = " + std::to_string(min_scale) + ": must be in (0, 1]");
  }
  if (!(std::isfinite(bias_t) && bias_t > 0.0)) {
    throw std::invalid_argument("odometry calibration bias_t = " + std::to_string(bias_t) + ": must be > 0");
  }
  if (!(std::isfinite(max_scale) && max_scale >= 1.0)) {
    throw std::invalid_argument("odometry calibration max_scale = " + std::to_string(max_scale) + ": must be >= 1");
  }
}

OdometryCalibration::OdometryCalibration(OdometryCalibrationOptions options) : options_(options) { options_.check(); }

PoseIncrement OdometryCalibration::calibrated(const PoseIncrement& odometry) const {
  PoseIncrement out = odometry;
  const Eigen::Vector3d scale(translation_scale_, translation_scale_, heading_scale_);
  out.covariance = scale.asDiagonal() * odometry.covariance * scale.asDiagonal();
  return out;
}

Eigen::Matrix3d OdometryCalibration::plausibility(const PoseIncrement& odometry) const {
  const Eigen::Vector3d scale(std::max(1.0, translation_scale_), std::max(1.0, translation_scale_),
                              std::max(1.0, heading_scale_));
  return scale.asDiagonal() * odometry.covariance * scale.asDiagonal();
}

void OdometryCalibration::add(const PoseIncrement& raw_odometry, const ScanMatch& match) {
  if (!match.matched()) return;
  const Eigen::Matrix3d& H = match.data_information;
  if (!H.allFinite() || !match.data_gradient.allFinite()) return;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(0.5 * (H + H.transpose()));
  const double strongest = eigen.eigenvalues().maxCoeff();
  if (!(strongest > 0.0)) return;
  const Eigen::Vector3d h = eigen.eigenvalues().cwiseMax(kInformationFloor * strongest);
  const Eigen::Matrix3d data_covariance =
      eigen.eigenvectors() * h.cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
  // What the scans alone say, from their own gradient at the match: it does not depend on
  // the prior, also where the match left a direction to the odometry (a corridor's length,
  // the translation of a turn on the spot), whose variance then says how little it tells.
  Eigen::Vector3d data_only = match.increment.delta.vector() - data_covariance * match.data_gradient;
  Eigen::Vector3d difference = data_only - raw_odometry.delta.vector();
  difference.z() = wrapAngle(difference.z());
  if (!difference.allFinite()) return;

  const double heading_data = data_covariance(2, 2);
  const double heading_odometry = raw_odometry.covariance(2, 2);
  // A sample counts where the scans tell at least as much as the odometry's model does.
  if (heading_odometry > 0.0 && heading_data <= heading_odometry) {
    heading_.push_back({difference.z(), heading_odometry, heading_data});
    if (static_cast<int>(heading_.size()) > options_.window) heading_.pop_front();
  }
  const Eigen::Matrix2d translation_data = data_covariance.topLeftCorner<2, 2>();
  const Eigen::Matrix2d translation_odometry = raw_odometry.covariance.topLeftCorner<2, 2>();
  if (translation_odometry.determinant() > 0.0 && translation_data.trace() <= translation_odometry.trace()) {
    translation_.push_back({difference.head<2>(), translation_odometry, translation_data});
    if (static_cast<int>(translation_.size()) > options_.window) translation_.pop_front();
  }
  refit();
}

void OdometryCalibration::refit() {
  const double lo = options_.min_scale * options_.min_scale;
  const double hi = options_.max_scale * options_.max_scale;
  if (static_cast<int>(heading_.size()) >= options_.min_samples) {
    const auto logLikelihood = [this](double k2) {
      double sum = 0.0;
      for (const HeadingSample& s : heading_) {
        const double v = k2 * s.odometry_variance_rad2 + s.data_variance_rad2;
        sum += -0.5 * std::log(v) - 0.5 * std::min(kCap1, s.difference_rad * s.difference_rad / v);
      }
      return sum;
    };
    // The scans measure the odometry's noise only down to their own: where the odometry's
    // scaled variance would fall below the data's, the disagreements are the data's noise and
    // say nothing of the odometry's (the likelihood then runs to the smallest scale allowed,
    // and a prior that tight pulls every match towards the odometry's systematic errors, a
    // turn 3 % short every time). The floor is the median ratio of the two.
    std::vector<double> ratios;
    ratios.reserve(heading_.size());
    for (const HeadingSample& s : heading_) ratios.push_back(s.data_variance_rad2 / s.odometry_variance_rad2);
    const double floor2 = std::clamp(median(ratios), lo, hi);
    heading_scale_ = std::sqrt(bestScale2(floor2, hi, logLikelihood));
    // A systematic error (turns a few percent short, a heading drift per metre) is no noise:
    // a prior tightened to its size pulls every match towards it. When the disagreements'
    // median is bias_t standard errors or more from zero (robust: the spread from the median
    // absolute deviation, so that wrong matches neither make a bias nor hide one), the
    // heading is not trusted beyond its model.
    std::vector<double> differences;
    differences.reserve(heading_.size());
    for (const HeadingSample& s : heading_) differences.push_back(s.difference_rad);
    const double centre = median(differences);
    for (double& d : differences) d = std::abs(d - centre);
    const double sigma = 1.4826 * median(differences);
    const double standard_error = 1.2533 * sigma / std::sqrt(static_cast<double>(heading_.size()));
    heading_biased_ = std::abs(centre) > options_.bias_t * standard_error;
    if (heading_biased_) heading_scale_ = std::max(heading_scale_, 1.0);
  }
  if (options_.translation && static_cast<int>(translation_.size()) >= options_.min_samples) {
    const auto logLikelihood = [this](double k2) {
      double sum = 0.0;
      for (const TranslationSample& s : translation_) {
        const Eigen::Matrix2d S = k2 * s.odometry_covariance_m2 + s.data_covariance_m2;
        const double det = S.determinant();
        if (!(det > 0.0)) continue;
        const double d2 = s.difference_m.dot(S.inverse() * s.difference_m);
        sum += -0.5 * std::log(det) - 0.5 * std::min(kCap2, d2);
      }
      return sum;
    };
    // The same floor, by the traces.
    std::vector<double> ratios;
    ratios.reserve(translation_.size());
    for (const TranslationSample& s : translation_) {
      ratios.push_back(s.data_covariance_m2.trace() / s.odometry_covariance_m2.trace());
    }
    translation_scale_ = std::sqrt(bestScale2(std::clamp(median(ratios), lo, hi), hi, logLikelihood));
  }
}

}  // namespace tankside::core
