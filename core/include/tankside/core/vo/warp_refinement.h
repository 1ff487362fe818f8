#pragma once
// Sub-pixel refinement of a template match at full resolution: Gauss-Newton image alignment
// (inverse compositional Lucas-Kanade) of a template region of the previous frame onto the
// current frame, over a translation and a small rotation about the template's centre, with
// the template's gain and offset matched to the current frame at every step so that a lamp
// brighter or dimmer than before does not bias the shift.
//
// Pixels: +u right, +v down, full resolution. A point x of the template region in `previous`
// is seen at R(rotation) (x - centre) + centre + translation in `current`.

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

namespace tankside::core {

struct WarpRefinementOptions {
  int stride_px = 2;  // use every n-th template pixel in u and v
  int max_iterations = 12;
  double converged_px = 1e-3;  // stop when the update moves no template pixel farther
  // ... or farther than this share of the alignment's own one-sigma uncertainty (from its
  // residual and Gauss-Newton matrix): on a noisy pair the last steps wander within the
  // noise, and a settled alignment is not made to hit an absolute step. 0: off.
  double settled_fraction = 0.0;
};

struct RigidWarp {
  Eigen::Vector2d translation_px = Eigen::Vector2d::Zero();
  double rotation_rad = 0.0;  // in image axes: + turns +u towards +v
};

struct WarpRefinement {
  bool converged = false;
  int iterations = 0;
  RigidWarp warp{};
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // the template's centre in `previous`
  // Least-squares covariance of (translation u, translation v, rotation).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double score = 0.0;          // normalised cross-correlation at the final warp
  double used_fraction = 0.0;  // template pixels that stayed inside `current`

  // Where the point `previous_px` of the previous frame is seen in the current one.
  Eigen::Vector2d map(const Eigen::Vector2d& previous_px) const;
};

// The point the rotation turns about for a template `region` of a frame of `size`: the
// centre of the part of the region that refineWarp uses.
Eigen::Vector2d warpCentre(const cv::Rect& region, const cv::Size& size);

// `previous` is a CV_32F image (smooth enough for its gradient to be meaningful), and
// `current_spline` the cubic B-spline coefficients (cubicSplineCoefficients) of the current
// one, of the same size: the current frame is sampled at the warped positions through its
// spline, which leaves no bias that depends on the fraction of a pixel. `region` lies
// inside `previous`. Starts from `initial`.
WarpRefinement refineWarp(const cv::Mat& previous, const cv::Mat& current_spline, const cv::Rect& region,
                          const RigidWarp& initial, const WarpRefinementOptions& options);

}  // namespace tankside::core
