#include "tankside/core/vo/shift_estimator.h"

#include <algorithm>
#include <cmath>
#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "tankside/core/vo/correlation_peak.h"
#include "tankside/core/vo/laplacian_filter.h"
#include "tankside/core/vo/sub_template_start.h"
#include "tankside/core/vo/warp_refinement.h"

namespace tankside::core {

namespace {

constexpr double kTableOneGain = 49.0;

std::string formatNumber(double value) {
  std::ostringstream text;
  text.precision(3);
  text << value;
  return text.str();
}

// The template's top-left corner in the resampled previous frame: centred, or (refined
// method) offset against the predicted motion so that it is seen near the current centre.
cv::Rect templateRect(const cv::Size& resampled, double fraction,
                      const Eigen::Vector2d& offset_px) {
  const int width =
      std::clamp(static_cast<int>(std::lround(fraction * resampled.width)), 4, resampled.width);
  const int height =
      std::clamp(static_cast<int>(std::lround(fraction * resampled.height)), 4, resampled.height);
  const double x = 0.5 * (resampled.width - width) + offset_px.x();
  const double y = 0.5 * (resampled.height - height) + offset_px.y();
  const int left = std::clamp(static_cast<int>(std::lround(x)), 0, resampled.width - width);
  const int top = std::clamp(static_cast<int>(std::lround(y)), 0, resampled.height - height);
  return {left, top, width, height};
}

// Variance that white noise of unit variance keeps through the refined preparation (the
// sigma-1 Gaussian, then Table 1), and through Table 1 alone (the smoothed grey image is
// rounded to whole DN: 1/12 DN^2 of white noise of its own).
double preparedNoiseGain() {
  static const double gain = [] {
    cv::Mat impulse = cv::Mat::zeros(31, 31, CV_32F);
    impulse.at<float>(15, 15) = 1.0f;
    cv::Mat smoothed;
    cv::GaussianBlur(impulse, smoothed, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_CONSTANT);
    cv::Mat filtered;
    cv::filter2D(smoothed, filtered, CV_32F, tableOneKernel(), cv::Point(-1, -1), 0.0, cv::BORDER_CONSTANT);
    return cv::sum(filtered.mul(filtered))[0];
  }();
  return gain;
}
constexpr double kTableOneNoiseGain = 48.0 * 48.0 + 48.0;

// The correlation a right alignment of the two frames would have, from each one's measured
// noise against its filtered variance over the compared regions.
double noiseLimitedScore(const PreparedFrame& previous, const cv::Rect& previous_region, const PreparedFrame& current,
                         const cv::Rect& current_region) {
  const auto signalShare = [](const PreparedFrame& frame, const cv::Rect& region) {
    const cv::Rect inside = region & cv::Rect(0, 0, frame.smoothed.cols, frame.smoothed.rows);
    if (inside.area() < 16) return 0.0;
    cv::Scalar mean;
    cv::Scalar deviation;
    cv::meanStdDev(frame.smoothed(inside), mean, deviation);
    const double variance = deviation[0] * deviation[0];
    if (!(variance > 0.0)) return 0.0;
    const double noise =
        frame.noise_dn * frame.noise_dn * preparedNoiseGain() + kTableOneNoiseGain / 12.0 + frame.jpeg_noise_var;
    return std::max(0.0, 1.0 - noise / variance);
  };
  return std::sqrt(signalShare(previous, previous_region) * signalShare(current, current_region));
}

// The spread (robust sigma) of the correlation surface away from its highest peak: what the
// template's correlation with floor it does not match reaches.
double nullSpread(const cv::Mat& surface, cv::Point peak, int radius) {
  std::vector<float> values;
  values.reserve(static_cast<std::size_t>(surface.total()));
  for (int y = 0; y < surface.rows; ++y) {
    const float* row = surface.ptr<float>(y);
    for (int x = 0; x < surface.cols; ++x) {
      if (std::abs(x - peak.x) <= radius && std::abs(y - peak.y) <= radius) continue;
      values.push_back(row[x]);
    }
  }
  if (values.size() < 16) return 1.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  const float median = *middle;
  for (float& v : values) v = std::abs(v - median);
  std::nth_element(values.begin(), middle, values.end());
  return 1.4826 * static_cast<double>(*middle);
}

ShiftEstimate invalid(ShiftEstimate estimate, std::string reason) {
  estimate.valid = false;
  estimate.reason = std::move(reason);
  return estimate;
}

}  // namespace

ShiftEstimate estimateShift(const PreparedFrame& previous, const PreparedFrame& current,
                            const VoOptions& options,
                            const std::optional<Eigen::Vector2d>& predicted_shift_px,
                            const std::optional<ShiftPrior>& prior, ShiftDiagnostics* diagnostics) {
  // A prior is a prediction too, with its own gate, where no prediction of its own is given.
  const bool has_prediction = prior.has_value() || predicted_shift_px.has_value();
  const Eigen::Vector2d prediction_px =
      predicted_shift_px ? *predicted_shift_px : prior ? prior->shift_px : Eigen::Vector2d::Zero();
  const double prediction_gate_px = predicted_shift_px || !prior ? options.prediction_gate_px : prior->gate_px;
  // Why a frame with a prior has no answer: nothing within its gate.
  const auto outsidePrior = [&prior] {
    return "no alignment within " + formatNumber(prior->gate_px) + " px of the predicted shift (" +
           formatNumber(prior->shift_px.x()) + ", " + formatNumber(prior->shift_px.y()) + ")";
  };
  if (previous.size != current.size) {
    throw std::invalid_argument(
        "visual odometry: frames differ in size (" + std::to_string(previous.size.width) + "x" +
        std::to_string(previous.size.height) + " then " + std::to_string(current.size.width) + "x" +
        std::to_string(current.size.height) + ")");
  }
  if (previous.resample_factor != current.resample_factor ||
      previous.resample_factor != options.resample_factor) {
    throw std::invalid_argument(
        "visual odometry: frames were prepared with another resample factor");
  }
  const bool refined = options.method == VoMethod::kRefined;
  const int factor = options.resample_factor;
  const Eigen::Vector2d offset = refined && options.predict_template && has_prediction
                                     ? Eigen::Vector2d(-prediction_px / factor)
                                     : Eigen::Vector2d::Zero();
  const cv::Rect rect = templateRect(previous.resampled.size(), options.template_fraction, offset);
  const cv::Mat templ = previous.resampled(rect);
  if (diagnostics != nullptr) {
    *diagnostics = ShiftDiagnostics{};
    diagnostics->resample_factor = factor;
    diagnostics->template_rect = rect;
  }

  ShiftEstimate estimate;
  estimate.template_left_px = static_cast<double>(rect.x * factor);
  estimate.template_top_px = static_cast<double>(rect.y * factor);
  estimate.template_width_px = static_cast<double>(rect.width * factor);
  estimate.template_height_px = static_cast<double>(rect.height * factor);
  cv::Scalar mean;
  cv::Scalar deviation;
  cv::meanStdDev(templ, mean, deviation);
  estimate.texture_dn = deviation[0] / kTableOneGain;
  if (!(deviation[0] > 0.0)) {
    return invalid(estimate, "no texture: the template is uniform");
  }

  // Eq. 12 over every template position in the resampled current frame.
  cv::Mat surface;
  cv::matchTemplate(current.resampled, templ, surface, cv::TM_CCOEFF_NORMED);
  const int max_peaks = refined ? std::max(2, options.max_candidates) : 2;
  // With a prior, only peaks within its gate (and a resampled pixel, the surface's step) are
  // candidates: on a periodic floor the other periods' peaks, as high or higher, are no
  // rivals of the one the motion is known to be near.
  cv::Mat allowed;
  if (refined && prior) {
    allowed = cv::Mat::zeros(surface.size(), CV_8U);
    const double reach_px = prior->gate_px + factor;
    for (int y = 0; y < surface.rows; ++y) {
      auto* row = allowed.ptr<std::uint8_t>(y);
      for (int x = 0; x < surface.cols; ++x) {
        const Eigen::Vector2d coarse(factor * (x - rect.x), factor * (y - rect.y));
        if ((coarse - prior->shift_px).squaredNorm() <= reach_px * reach_px) row[x] = 1;
      }
    }
  }
  const CorrelationPeaks peaks = findCorrelationPeaks(surface, options.lobe_radius_px, max_peaks, allowed);
  if (peaks.peaks.empty()) {
    return invalid(estimate, outsidePrior() + ": the frame does not reach that far");
  }
  const CorrelationPeak& best = peaks.best();
  if (diagnostics != nullptr) {
    diagnostics->surface = surface.clone();
    diagnostics->peak = best.location;
  }
  estimate.score = best.score;
  estimate.peak_ratio = peaks.peakRatio();
  estimate.sharpness = best.sharpness;
  // Eq. 13 in full-resolution pixels: where the template was found minus where it was taken.
  const auto coarseShift = [&](const CorrelationPeak& peak) {
    return Eigen::Vector2d(peak.location.x - rect.x, peak.location.y - rect.y);
  };
  estimate.du_px = factor * coarseShift(best).x();
  estimate.dv_px = factor * coarseShift(best).y();

  if (!refined) {
    // Quantisation of the integer peak: uniform over one resampled pixel.
    estimate.covariance_px2 = Eigen::Matrix2d::Identity() * (factor * factor / 12.0);
    estimate.valid = true;
    return estimate;
  }

  if (estimate.texture_dn < options.min_texture_dn) {
    return invalid(estimate, "too little texture: " + formatNumber(estimate.texture_dn) + " DN < " +
                                 formatNumber(options.min_texture_dn) + " DN");
  }

  // Full-resolution alignment of the same template region from the resampled peak, and from
  // each competing peak that comes close to it: on a periodic floor the resampled surface
  // cannot tell the periods apart, the full-resolution correlation usually can.
  const cv::Rect region(rect.x * factor, rect.y * factor, rect.width * factor,
                        rect.height * factor);
  WarpRefinementOptions refine;
  refine.stride_px = options.refine_stride_px;
  refine.max_iterations = options.max_refine_iterations;
  refine.converged_px = 5e-3;
  refine.settled_fraction = options.settled_fraction;
  WarpRefinementOptions sparse_pass = refine;
  sparse_pass.stride_px = 2 * refine.stride_px;
  sparse_pass.converged_px = 0.05;
  struct Candidate {
    RigidWarp initial;
    WarpRefinement refinement;
    // Second peak / peak of the resampled surface the start came from.
    double surface_ratio = 0.0;
  };
  // The full pass from `start`, continued from where it stopped while it is still moving.
  const auto polish = [&](const RigidWarp& start) {
    WarpRefinement r = refineWarp(previous.smoothed, current.spline, region, start, refine);
    for (int k = 0; k < options.refine_continuations && !r.converged && r.used_fraction > 0.0; ++k) {
      const int done = r.iterations;
      r = refineWarp(previous.smoothed, current.spline, region, r.warp, refine);
      r.iterations += done;
    }
    return r;
  };
  SubTemplateStartOptions sub_start;
  sub_start.max_rotation_rad = options.max_rotation_deg * CV_PI / 180.0;
  // A start with the turn already in it, from the sub-templates' peaks around the shift
  // `shift_rs` (resampled pixels); a pure translation where they do not agree.
  const auto alignFrom = [&](Candidate& candidate) {
    // A sparse pass brings the warp to a tenth of a pixel at a quarter of the cost; the
    // full pass then only has to polish it.
    const WarpRefinement sparse =
        refineWarp(previous.smoothed, current.spline, region, candidate.initial, sparse_pass);
    const RigidWarp start = sparse.converged ? sparse.warp : candidate.initial;
    candidate.refinement = polish(start);
  };
  // From the shift `shift_rs` (resampled pixels) at no turn; where that does not settle on a
  // convincing correlation, again from the start the sub-templates' peaks give, with the turn
  // in it (most frames turn little, and the first start costs nothing more).
  // A settled alignment this high is a solution, right or wrong, that a start with the turn in
  // it would not change; below it (a wrong local optimum's correlation is near 0) that start is
  // tried. It decides only how much work is done, never what is accepted.
  constexpr double kConvincingScore = 0.5;
  const Eigen::Vector2d template_centre_rs(rect.x + 0.5 * (rect.width - 1), rect.y + 0.5 * (rect.height - 1));
  const auto startFrom = [&](const Eigen::Vector2d& shift_rs, double radius_px,
                             const Eigen::Vector2d& pivot_rs) {
    Candidate candidate;
    candidate.initial.translation_px = factor * shift_rs;
    alignFrom(candidate);
    if (options.max_rotation_deg > 0.0 &&
        !(candidate.refinement.converged && candidate.refinement.score >= kConvincingScore)) {
      sub_start.search_radius_px = radius_px;
      const SubTemplateStart found = subTemplateStart(previous.resampled, current.resampled, rect, pivot_rs, shift_rs, factor,
                                                      region, previous.size, sub_start);
      if (found.found) {
        Candidate turned;
        turned.initial = found.warp;
        alignFrom(turned);
        if (turned.refinement.converged &&
            (!candidate.refinement.converged || turned.refinement.score > candidate.refinement.score)) {
          candidate = turned;
        }
      }
    }
    return candidate;
  };
  std::vector<Candidate> candidates;
  for (const CorrelationPeak& peak : peaks.peaks) {
    if (!candidates.empty() && !(peak.score > options.candidate_fraction * best.score)) break;
    candidates.push_back(startFrom(coarseShift(peak) + peak.subpixel_offset, 2.0, template_centre_rs));
    candidates.back().surface_ratio = peaks.peakRatio();
  }
  // The prior is a start of its own where no peak's start is already close to it: its
  // period's peak may be low on a faint or blurred frame. Its sub-templates look no farther
  // than its gate allows.
  const bool prior_started = prior && std::any_of(candidates.begin(), candidates.end(), [&](const Candidate& c) {
                               return (c.initial.translation_px - prior->shift_px).norm() <= factor;
                             });
  if (prior && !prior_started) {
    candidates.push_back(startFrom(prior->shift_px / factor, 1.0 + prior->gate_px / factor,
                                   Eigen::Vector2d(0.5 * previous.size.width / factor - 0.5,
                                                   0.5 * previous.size.height / factor - 0.5)));
    candidates.back().surface_ratio = peaks.peakRatio();
  }
  const auto shiftOf = [&](const Candidate& c) {
    const Eigen::Vector2d middle(0.5 * (previous.size.width - 1), 0.5 * (previous.size.height - 1));
    return Eigen::Vector2d(c.refinement.map(middle) - middle);
  };
  const auto acceptable = [&](const Candidate& c) {
    if (!c.refinement.converged ||
        (c.refinement.warp.translation_px - c.initial.translation_px).norm() > 1.5 * factor) {
      return false;
    }
    // With a prior, only the solutions it allows compete: the other periods of a
    // periodic floor are not rivals of the one the motion is known to be near.
    return !prior || (shiftOf(c) - prior->shift_px).norm() <= prior->gate_px;
  };
  // A turn of several degrees lowers the resampled peak of the template as it was taken, and a
  // peak of floor it does not match may then stand above it: when no start led to a
  // convincing alignment, the template is searched for again turned either way.
  const auto convincing = [&] {
    return std::any_of(candidates.begin(), candidates.end(),
                       [&](const Candidate& c) { return acceptable(c) && c.refinement.score >= options.min_score; });
  };
  if (options.max_rotation_deg > 0.0 && !convincing()) {
    const double half_deg = 0.5 * options.max_rotation_deg;
    const cv::Point2f pivot(static_cast<float>(rect.x + 0.5 * (rect.width - 1)),
                            static_cast<float>(rect.y + 0.5 * (rect.height - 1)));
    cv::Mat turned;
    cv::Mat turned_surface;
    for (const double angle_deg : {-half_deg, half_deg}) {
      // The previous frame as the current one would see it turned by angle (+u towards +v).
      cv::warpAffine(previous.resampled, turned, cv::getRotationMatrix2D(pivot, -angle_deg, 1.0),
                     previous.resampled.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
      cv::matchTemplate(current.resampled, turned(rect), turned_surface, cv::TM_CCOEFF_NORMED);
      const CorrelationPeaks turned_peaks = findCorrelationPeaks(turned_surface, options.lobe_radius_px, 2, allowed);
      if (turned_peaks.peaks.empty()) continue;
      const CorrelationPeak& peak = turned_peaks.best();
      candidates.push_back(startFrom(coarseShift(peak) + peak.subpixel_offset, 2.0, template_centre_rs));
      candidates.back().surface_ratio = turned_peaks.peakRatio();
    }
  }
  const Candidate* chosen = nullptr;
  const Candidate* rival = nullptr;
  for (const Candidate& c : candidates) {
    if (!acceptable(c)) continue;
    if (chosen == nullptr || c.refinement.score > chosen->refinement.score) {
      // Two starts that end at the same alignment are one solution, not rivals.
      if (chosen == nullptr || (shiftOf(c) - shiftOf(*chosen)).norm() > 1.0) rival = chosen;
      chosen = &c;
    } else if ((shiftOf(c) - shiftOf(*chosen)).norm() > 1.0 &&
               (rival == nullptr || c.refinement.score > rival->refinement.score)) {
      rival = &c;
    }
  }
  if (chosen == nullptr && prior) {
    return invalid(estimate, outsidePrior());
  }
  if (chosen == nullptr) {
    const WarpRefinement& first = candidates.front().refinement;
    if (!first.converged) {
      return invalid(estimate, "sub-pixel alignment did not converge in " +
                                   std::to_string(first.iterations) + " iterations");
    }
    return invalid(
        estimate,
        "sub-pixel alignment moved " +
            formatNumber(
                (first.warp.translation_px - candidates.front().initial.translation_px).norm()) +
            " px from the correlation peak");
  }
  const WarpRefinement& refinement = chosen->refinement;
  // The resampled peak's height depends on where the motion falls between resampled pixels;
  // the aligned full-resolution correlation does not, so it is the one that is judged.
  estimate.score = refinement.score;
  if (rival != nullptr) {
    estimate.peak_ratio = std::max(0.0, rival->refinement.score) / refinement.score;
  } else {
    // The surface the solution was found on: a turned template's, where the turn spoilt the
    // template as taken.
    estimate.peak_ratio = chosen->surface_ratio;
  }
  const Eigen::Vector2d centre(0.5 * (previous.size.width - 1), 0.5 * (previous.size.height - 1));
  const Eigen::Vector2d shift = refinement.map(centre) - centre;
  estimate.du_px = shift.x();
  estimate.dv_px = shift.y();
  estimate.dtheta_rad = refinement.warp.rotation_rad;
  // A shift that continues the previous motion needs less correlation to be believed: on a
  // blurred or noisy stretch of floor the true match stays the best one, only lower.
  const bool as_predicted =
      has_prediction && (shift - prediction_px).norm() <= prediction_gate_px;
  // What the frames' own noise leaves of a right alignment's correlation: a noisy pair is
  // judged against that, not against a clean pair's.
  const cv::Rect current_region(static_cast<int>(std::lround(region.x + shift.x())),
                                static_cast<int>(std::lround(region.y + shift.y())), region.width, region.height);
  const double noise_limit =
      options.noiseSetsThreshold() ? noiseLimitedScore(previous, region, current, current_region) : 1.0;
  const double from_noise =
      std::clamp(noise_limit - options.noise_score_margin, std::min(options.min_score_floor, options.min_score),
                 options.min_score);
  // Where the model of the noise does not explain the correlation (a blur that differs between
  // the frames, resampling in the camera, a compression it does not see), a correlation far
  // above what the template reaches on floor it does not match, with no rival and a
  // well-determined shift (below), is still a right alignment.
  const double null_sigma = nullSpread(surface, best.location, std::max(3, options.lobe_radius_px));
  // Floor the template only partly matches (a shift that lines up half of a woven fabric's
  // threads, say) can stand far above unmatched floor too, but not near what the noise allows.
  const double from_significance =
      options.significance_sigmas > 0.0
          ? std::max({options.min_score_floor, options.significance_sigmas * null_sigma,
                      options.min_noise_share * noise_limit})
          : options.min_score;
  double min_score = std::min({options.min_score, from_noise, from_significance});
  if (as_predicted) min_score = std::min(min_score, options.min_score_when_predicted);
  if (estimate.score < min_score) {
    const std::string weak = "weak match: correlation " + formatNumber(estimate.score) + " < " +
                             formatNumber(min_score) + " after alignment" + (as_predicted ? " (as predicted)" : "") +
                             ", the frames' noise allowing " + formatNumber(noise_limit) +
                             ", unmatched floor reaching " + formatNumber(null_sigma) + " (1 sigma)";
    if (prior) {
      return invalid(estimate, outsidePrior() + " matches: " + weak);
    }
    return invalid(estimate, weak);
  }
  if (estimate.peak_ratio > options.max_peak_ratio) {
    return invalid(estimate, "ambiguous match: second peak " + formatNumber(estimate.peak_ratio) +
                                 " of the first (> " + formatNumber(options.max_peak_ratio) + ")");
  }
  // The alignment's own uncertainty of its translation in its worst direction, and against its
  // best: a floor whose texture runs one way (stripes, a single edge) or is too faint to pin
  // the shift down is refused, however high its correlation.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> spread(refinement.covariance.topLeftCorner<2, 2>());
  const double worst_sigma_px = std::sqrt(std::max(0.0, spread.eigenvalues()(1)));
  const double best_sigma_px = std::sqrt(std::max(1e-300, spread.eigenvalues()(0)));
  if (!(worst_sigma_px <= options.max_shift_sigma_px)) {
    return invalid(estimate, "ill-determined shift: " + formatNumber(worst_sigma_px) + " px sigma (> " +
                                 formatNumber(options.max_shift_sigma_px) + " px)");
  }
  if (!(worst_sigma_px <= options.max_sigma_ratio * best_sigma_px)) {
    return invalid(estimate, "one-directional texture: shift sigma " + formatNumber(worst_sigma_px) + " px across " +
                                 formatNumber(best_sigma_px) + " px (ratio > " +
                                 formatNumber(options.max_sigma_ratio) + ")");
  }
  // Propagate (t, theta) to the image centre's shift, then add the model-error floor.
  Eigen::Matrix<double, 2, 3> jacobian;
  const Eigen::Vector2d arm = centre - refinement.centre_px;
  const double c = std::cos(refinement.warp.rotation_rad);
  const double s = std::sin(refinement.warp.rotation_rad);
  jacobian << 1.0, 0.0, -s * arm.x() - c * arm.y(), 0.0, 1.0, c * arm.x() - s * arm.y();
  estimate.covariance_px2 =
      jacobian * refinement.covariance * jacobian.transpose() +
      Eigen::Matrix2d::Identity() * (options.min_shift_sigma_px * options.min_shift_sigma_px);
  estimate.dtheta_variance_rad2 =
      refinement.covariance(2, 2) + options.min_rotation_sigma_rad * options.min_rotation_sigma_rad;
  estimate.valid = true;
  return estimate;
}

}  // namespace tankside::core
