#pragma once
// A start for the full-resolution alignment that already knows the turn: the template is cut
// into a grid of sub-templates, each found again near where a trial turn about the template's
// centre and the template's shift put it (resampled frames, eq. 12), and a rotation and
// translation are fitted to their displacements; the trial turn whose fit the most
// sub-templates agree with wins. A Gauss-Newton alignment started at rotation 0 sees a turn of
// a few degrees as several pixels at the template's corners, beyond what it can pull in; the
// sub-templates see it as a small shift each. The trial turns are close enough that each
// sub-template is looked for within a small window, so that on a periodic floor it is not
// taken for its neighbour one period away.
//
// Pixels: +u right, +v down. The warp is in full-resolution pixels, about the template
// region's centre as refineWarp (warp_refinement.h) takes it.

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "tankside/core/vo/warp_refinement.h"

namespace tankside::core {

struct SubTemplateStartOptions {
  int grid = 3;                    // sub-templates per side
  double size_fraction = 0.4;      // each one's side as a share of the template's
  double max_rotation_rad = 0.1;   // the largest trial turn, either way
  double search_radius_px = 2.0;   // resampled pixels around each trial position
  double min_score = 0.3;          // least correlation of a sub-template's peak
  double max_residual_px = 0.75;   // resampled pixels off the fitted motion: an outlier
  int min_inliers = 4;
};

struct SubTemplateStart {
  bool found = false;
  RigidWarp warp{};
  int inliers = 0;
  double rms_residual_px = 0.0;  // of the inliers, resampled pixels
};

// `previous_resampled` and `current_resampled` are CV_32F resampled frames (factor
// `factor`), `template_rect` the template in the previous one and `shift_rs` the shift of the
// point `pivot_rs` (resampled pixels, sub-pixel): a correlation peak's shift of the template's
// centre, or a prior's of the frame's centre (which a turn moves the template's centre from). `region` is the template at full resolution and `full_size` the full frame.
SubTemplateStart subTemplateStart(const cv::Mat& previous_resampled, const cv::Mat& current_resampled,
                                  const cv::Rect& template_rect, const Eigen::Vector2d& pivot_rs,
                                  const Eigen::Vector2d& shift_rs, int factor,
                                  const cv::Rect& region, const cv::Size& full_size,
                                  const SubTemplateStartOptions& options);

}  // namespace tankside::core
