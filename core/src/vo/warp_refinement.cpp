#include "tankside/core/vo/warp_refinement.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "tankside/core/vo/cubic_spline_image.h"

namespace tankside::core {

namespace {

struct TemplatePixel {
  float value;
  Eigen::Vector2f offset;    // from the template's centre
  Eigen::Vector3f steepest;  // gradient times the warp's Jacobian at identity
};

Eigen::Matrix2d rotation(double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return (Eigen::Matrix2d() << c, -s, s, c).finished();
}

}  // namespace

Eigen::Vector2d WarpRefinement::map(const Eigen::Vector2d& previous_px) const {
  return rotation(warp.rotation_rad) * (previous_px - centre_px) + centre_px + warp.translation_px;
}

Eigen::Vector2d warpCentre(const cv::Rect& region, const cv::Size& size) {
  const cv::Rect inner = region & cv::Rect(1, 1, size.width - 2, size.height - 2);
  return {inner.x + 0.5 * (inner.width - 1), inner.y + 0.5 * (inner.height - 1)};
}

WarpRefinement refineWarp(const cv::Mat& previous, const cv::Mat& current_spline, const cv::Rect& region,
                          const RigidWarp& initial, const WarpRefinementOptions& options) {
  CV_Assert(previous.type() == CV_32FC1 && current_spline.type() == CV_32FC1);
  CV_Assert(previous.size() == current_spline.size());
  const cv::Rect inner = region & cv::Rect(1, 1, previous.cols - 2, previous.rows - 2);
  WarpRefinement result;
  result.warp = initial;
  result.centre_px = warpCentre(region, previous.size());
  const int stride = std::max(1, options.stride_px);

  // The template and its steepest-descent images, computed once (inverse compositional).
  std::vector<TemplatePixel> pixels;
  pixels.reserve(static_cast<std::size_t>(inner.area() / (stride * stride) + 1));
  for (int v = inner.y; v < inner.y + inner.height; v += stride) {
    const float* row = previous.ptr<float>(v);
    const float* up = previous.ptr<float>(v - 1);
    const float* down = previous.ptr<float>(v + 1);
    for (int u = inner.x; u < inner.x + inner.width; u += stride) {
      const float gu = 0.5f * (row[u + 1] - row[u - 1]);
      const float gv = 0.5f * (down[u] - up[u]);
      const float du = static_cast<float>(u - result.centre_px.x());
      const float dv = static_cast<float>(v - result.centre_px.y());
      pixels.push_back({row[u], {du, dv}, {gu, gv, -gu * dv + gv * du}});
    }
  }
  if (pixels.size() < 16) return result;

  // The Gauss-Newton matrix over all template pixels, once; the few that a warp carries
  // outside the current frame are taken out again in the iteration that loses them.
  Eigen::Matrix3d full_hessian = Eigen::Matrix3d::Zero();
  for (const TemplatePixel& px : pixels) {
    const Eigen::Vector3d sd = px.steepest.cast<double>();
    full_hessian.noalias() += sd * sd.transpose();
  }

  std::vector<float> warped(pixels.size());
  std::vector<unsigned char> inside(pixels.size());
  Eigen::Matrix3d hessian = full_hessian;
  double residual_sq = 0.0;
  std::size_t used = 0;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    result.iterations = iteration + 1;
    const Eigen::Matrix2f r = rotation(result.warp.rotation_rad).cast<float>();
    const Eigen::Vector2f origin = (result.centre_px + result.warp.translation_px).cast<float>();
    // Gain and offset of the current frame relative to the template, over the pixels inside.
    double sum_t = 0.0, sum_i = 0.0, sum_tt = 0.0, sum_ii = 0.0, sum_ti = 0.0;
    used = 0;
    hessian = full_hessian;
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      const TemplatePixel& px = pixels[k];
      const Eigen::Vector2f p = r * px.offset + origin;
      inside[k] = sampleCubicSpline(current_spline, p.x(), p.y(), warped[k]);
      if (!inside[k]) {
        const Eigen::Vector3d sd = px.steepest.cast<double>();
        hessian.noalias() -= sd * sd.transpose();
        continue;
      }
      const double t = px.value;
      const double i = warped[k];
      sum_t += t;
      sum_i += i;
      sum_tt += t * t;
      sum_ii += i * i;
      sum_ti += t * i;
      ++used;
    }
    result.used_fraction = static_cast<double>(used) / static_cast<double>(pixels.size());
    if (used < 16) return result;
    const double n = static_cast<double>(used);
    const double mean_t = sum_t / n;
    const double mean_i = sum_i / n;
    const double var_t = sum_tt / n - mean_t * mean_t;
    const double var_i = sum_ii / n - mean_i * mean_i;
    if (!(var_t > 0.0) || !(var_i > 0.0)) return result;
    result.score = (sum_ti / n - mean_t * mean_i) / std::sqrt(var_t * var_i);
    // The current frame brought to the template's contrast: I' = mean_t + (I - mean_i) * gain.
    const float gain = static_cast<float>(std::sqrt(var_t / var_i));
    const float offset = static_cast<float>(mean_t - gain * mean_i);

    Eigen::Vector3f gradient = Eigen::Vector3f::Zero();
    float residual_sq_f = 0.0f;
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      if (!inside[k]) continue;
      const float e = gain * warped[k] + offset - pixels[k].value;
      gradient += pixels[k].steepest * e;
      residual_sq_f += e * e;
    }
    residual_sq = residual_sq_f;
    const Eigen::LDLT<Eigen::Matrix3d> solver(hessian);
    if (solver.info() != Eigen::Success) return result;
    const Eigen::Vector3d delta = solver.solve(gradient.cast<double>());
    if (!delta.allFinite()) return result;
    // W <- W o W(delta)^-1: rotation theta - dtheta, translation t - R(new) * dt.
    result.warp.rotation_rad -= delta.z();
    result.warp.translation_px -= rotation(result.warp.rotation_rad) * delta.head<2>();
    // The largest move of a template pixel under the update.
    const double reach = 0.5 * std::hypot(inner.width, inner.height);
    const double step_px = delta.head<2>().norm() + std::abs(delta.z()) * reach;
    double settled_px = options.converged_px;
    if (options.settled_fraction > 0.0 && used > 3) {
      // One sigma of the same reach from the noise the residual shows.
      const Eigen::Matrix3d spread =
          solver.solve(Eigen::Matrix3d::Identity()) * (residual_sq / static_cast<double>(used - 3));
      const double sigma_px = std::sqrt(std::max(0.0, spread(0, 0) + spread(1, 1))) +
                              std::sqrt(std::max(0.0, spread(2, 2))) * reach;
      settled_px = std::max(settled_px, options.settled_fraction * sigma_px);
    }
    if (step_px < settled_px) {
      result.converged = true;
      break;
    }
  }
  if (used > 3) {
    const double sigma_sq = residual_sq / static_cast<double>(used - 3);
    const Eigen::Matrix3d inverse = hessian.inverse();
    // The template's own gradient Jacobian stands for the current frame's, as the inverse
    // compositional algorithm does; the update's frame is the template's, rotated by the warp.
    Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
    j.topLeftCorner<2, 2>() = rotation(result.warp.rotation_rad);
    result.covariance = sigma_sq * j * inverse * j.transpose();
  }
  return result;
}

}  // namespace tankside::core
