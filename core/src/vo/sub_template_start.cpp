#include "tankside/core/vo/sub_template_start.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace tankside::core {

namespace {

struct SubMatch {
  Eigen::Vector2d from_px;  // sub-template centre in the previous frame, full resolution
  Eigen::Vector2d to_px;    // where it was found in the current frame
  double weight = 0.0;
  bool inlier = true;
};

// Vertex of the parabola through (-1, a), (0, b), (1, c), within half a pixel.
double vertex(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  if (!(curvature < 0.0)) return 0.0;
  return std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
}

// Weighted least-squares rotation and translation taking from (about `centre`) to to.
RigidWarp fitRigid(const std::vector<SubMatch>& matches, const Eigen::Vector2d& centre) {
  double total = 0.0;
  Eigen::Vector2d p_mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d q_mean = Eigen::Vector2d::Zero();
  for (const SubMatch& m : matches) {
    if (!m.inlier) continue;
    total += m.weight;
    p_mean += m.weight * (m.from_px - centre);
    q_mean += m.weight * (m.to_px - centre);
  }
  p_mean /= total;
  q_mean /= total;
  double cross = 0.0;
  double dot = 0.0;
  for (const SubMatch& m : matches) {
    if (!m.inlier) continue;
    const Eigen::Vector2d p = m.from_px - centre - p_mean;
    const Eigen::Vector2d q = m.to_px - centre - q_mean;
    cross += m.weight * (p.x() * q.y() - p.y() * q.x());
    dot += m.weight * p.dot(q);
  }
  RigidWarp warp;
  warp.rotation_rad = std::atan2(cross, dot);
  const double c = std::cos(warp.rotation_rad);
  const double s = std::sin(warp.rotation_rad);
  warp.translation_px = q_mean - Eigen::Vector2d(c * p_mean.x() - s * p_mean.y(), s * p_mean.x() + c * p_mean.y());
  return warp;
}

Eigen::Vector2d mapped(const RigidWarp& warp, const Eigen::Vector2d& centre, const Eigen::Vector2d& x) {
  const double c = std::cos(warp.rotation_rad);
  const double s = std::sin(warp.rotation_rad);
  const Eigen::Vector2d p = x - centre;
  return Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y()) + centre + warp.translation_px;
}

}  // namespace

// The matches of every sub-template around where `trial` puts it, and their robust fit.
struct TrialFit {
  RigidWarp warp{};
  int inliers = 0;
  double support = 0.0;  // the inliers' summed weights
  double sum_sq_px = 0.0;
};

SubTemplateStart subTemplateStart(const cv::Mat& previous_resampled, const cv::Mat& current_resampled,
                                  const cv::Rect& template_rect, const Eigen::Vector2d& pivot_rs,
                                  const Eigen::Vector2d& shift_rs, int factor,
                                  const cv::Rect& region, const cv::Size& full_size,
                                  const SubTemplateStartOptions& options) {
  SubTemplateStart start;
  const int grid = std::max(2, options.grid);
  const int sub_width = std::max(6, static_cast<int>(std::lround(options.size_fraction * template_rect.width)));
  const int sub_height = std::max(6, static_cast<int>(std::lround(options.size_fraction * template_rect.height)));
  const int radius = std::max(1, static_cast<int>(std::ceil(options.search_radius_px)));
  const cv::Rect frame(0, 0, current_resampled.cols, current_resampled.rows);
  // Resampled pixel i covers full-resolution pixels factor i .. factor i + factor - 1.
  const auto full = [factor](double resampled) { return factor * resampled + 0.5 * (factor - 1); };
  const Eigen::Vector2d centre_rs(template_rect.x + 0.5 * (template_rect.width - 1),
                                  template_rect.y + 0.5 * (template_rect.height - 1));
  // Trial turns close enough that the farthest sub-template moves at most a resampled pixel
  // from one to the next.
  const double lever_rs = 0.5 * std::hypot(template_rect.width - sub_width, template_rect.height - sub_height);
  const int steps = options.max_rotation_rad > 0.0
                        ? static_cast<int>(std::ceil(options.max_rotation_rad * lever_rs))
                        : 0;
  const Eigen::Vector2d centre = warpCentre(region, full_size);
  const double max_residual_px = options.max_residual_px * factor;

  TrialFit best;
  std::vector<SubMatch> matches;
  cv::Mat surface;
  // No turn first, then outwards either way; a fit that every sub-template agrees with closely
  // ends the search (most frames turn little).
  for (int n = 0; n <= 2 * steps; ++n) {
    const int k = (n + 1) / 2 * (n % 2 == 0 ? 1 : -1);
    const double trial = steps > 0 ? options.max_rotation_rad * k / steps : 0.0;
    const double c = std::cos(trial);
    const double s = std::sin(trial);
    matches.clear();
    for (int j = 0; j < grid; ++j) {
      for (int i = 0; i < grid; ++i) {
        const int left = template_rect.x + (template_rect.width - sub_width) * i / (grid - 1);
        const int top = template_rect.y + (template_rect.height - sub_height) * j / (grid - 1);
        const cv::Rect sub(left, top, sub_width, sub_height);
        const Eigen::Vector2d from_rs(left + 0.5 * (sub_width - 1), top + 0.5 * (sub_height - 1));
        const Eigen::Vector2d arm = from_rs - pivot_rs;
        const Eigen::Vector2d expected =
            Eigen::Vector2d(c * arm.x() - s * arm.y(), s * arm.x() + c * arm.y()) + pivot_rs + shift_rs;
        const int expected_x = static_cast<int>(std::lround(expected.x() - 0.5 * (sub_width - 1)));
        const int expected_y = static_cast<int>(std::lround(expected.y() - 0.5 * (sub_height - 1)));
        const cv::Rect window =
            cv::Rect(expected_x - radius, expected_y - radius, sub_width + 2 * radius, sub_height + 2 * radius) &
            frame;
        if (window.width < sub_width + 2 || window.height < sub_height + 2) continue;
        cv::matchTemplate(current_resampled(window), previous_resampled(sub), surface, cv::TM_CCOEFF_NORMED);
        double peak = 0.0;
        cv::Point at;
        cv::minMaxLoc(surface, nullptr, &peak, nullptr, &at);
        // A peak on the window's edge is not a maximum the window holds.
        if (!(peak >= options.min_score) || at.x == 0 || at.y == 0 || at.x + 1 == surface.cols ||
            at.y + 1 == surface.rows) {
          continue;
        }
        const auto value = [&](int x, int y) { return static_cast<double>(surface.at<float>(y, x)); };
        const double fx = vertex(value(at.x - 1, at.y), value(at.x, at.y), value(at.x + 1, at.y));
        const double fy = vertex(value(at.x, at.y - 1), value(at.x, at.y), value(at.x, at.y + 1));
        SubMatch m;
        const Eigen::Vector2d found_rs(window.x + at.x + fx + 0.5 * (sub_width - 1),
                                       window.y + at.y + fy + 0.5 * (sub_height - 1));
        m.from_px = Eigen::Vector2d(full(from_rs.x()), full(from_rs.y()));
        m.to_px = Eigen::Vector2d(full(found_rs.x()), full(found_rs.y()));
        m.weight = peak * peak;
        matches.push_back(m);
      }
    }
    if (static_cast<int>(matches.size()) < options.min_inliers) continue;
    TrialFit fit;
    fit.inliers = static_cast<int>(matches.size());
    fit.warp = fitRigid(matches, centre);
    // Drop the worst outlier and refit until every sub-template left agrees with the fit.
    for (;;) {
      SubMatch* worst = nullptr;
      double worst_residual = 0.0;
      for (SubMatch& m : matches) {
        if (!m.inlier) continue;
        const double residual = (mapped(fit.warp, centre, m.from_px) - m.to_px).norm();
        if (residual > worst_residual) {
          worst_residual = residual;
          worst = &m;
        }
      }
      if (worst == nullptr || worst_residual <= max_residual_px) break;
      worst->inlier = false;
      if (--fit.inliers < options.min_inliers) break;
      fit.warp = fitRigid(matches, centre);
    }
    if (fit.inliers < options.min_inliers) continue;
    for (const SubMatch& m : matches) {
      if (!m.inlier) continue;
      fit.support += m.weight;
      fit.sum_sq_px += (mapped(fit.warp, centre, m.from_px) - m.to_px).squaredNorm();
    }
    if (fit.support > best.support) best = fit;
    const int grid_size = grid * grid;
    if (fit.inliers == grid_size && std::sqrt(fit.sum_sq_px / fit.inliers) < 0.25 * factor) break;
  }
  if (best.inliers < options.min_inliers ||
      !(std::abs(best.warp.rotation_rad) <= options.max_rotation_rad + 0.5 / std::max(1.0, lever_rs))) {
    return start;
  }
  start.found = true;
  start.warp = best.warp;
  start.inliers = best.inliers;
  start.rms_residual_px = std::sqrt(best.sum_sq_px / best.inliers) / factor;
  return start;
}

}  // namespace tankside::core
