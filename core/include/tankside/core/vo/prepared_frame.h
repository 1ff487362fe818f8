#pragma once
// One downward frame after the seed paper's preprocessing (section 4.1): greyscale, the
// Table 1 Laplacian at full resolution, and the resampled copy that the template search
// runs on. The refined method also keeps a lightly smoothed full-resolution copy whose
// gradient drives its sub-pixel alignment.

#include <opencv2/core/mat.hpp>

#include "tankside/core/vo/vo_options.h"

namespace tankside::core {

struct PreparedFrame {
  cv::Size size{};    // of the input image, full-resolution pixels
  cv::Mat filtered;   // CV_32F, Table 1 at full resolution (of the smoothed image: refined)
  cv::Mat resampled;  // CV_32F, `filtered` averaged over resample_factor blocks
  cv::Mat smoothed;   // CV_32F, Table 1 of the smoothed image (refined method only)
  cv::Mat spline;     // CV_32F, cubic B-spline coefficients of `smoothed` (refined method only)
  // The grey image's own noise (one sigma, DN), measured from the frame alone (refined method
  // only): the mean absolute response of a 3x3 kernel that cancels locally planar intensity
  // (Immerkaer's estimator), on every other pixel of every other row. Texture finer than the
  // kernel counts as noise, so it errs towards more.
  double noise_dn = 0.0;
  // The variance a JPEG compression's rounding left in `smoothed` (jpeg_noise.h; refined
  // method only), which the sensor noise above does not see: 0 for a frame that shows none.
  double jpeg_noise_var = 0.0;
  int resample_factor = 1;
};

// A copy that shares no pixels with `frame`.
PreparedFrame clonePreparedFrame(const PreparedFrame& frame);

// Prepares frame after frame, reusing its own and the frames' buffers, so that a stream of
// equally sized frames allocates nothing after the first two.
class FramePreparer {
 public:
  explicit FramePreparer(const VoOptions& options) : options_(options) {}
  // A copy starts with scratch buffers of its own.
  FramePreparer(const FramePreparer& other) : options_(other.options_) {}
  FramePreparer& operator=(const FramePreparer& other) {
    if (this != &other) *this = FramePreparer(other.options_);
    return *this;
  }
  FramePreparer(FramePreparer&&) = default;
  FramePreparer& operator=(FramePreparer&&) = default;

  // Fills `frame` (keeping its buffers where they fit). Throws std::invalid_argument for an
  // empty, non-8-bit or too small image.
  void prepare(const cv::Mat& image, PreparedFrame& frame);

 private:
  VoOptions options_;
  cv::Mat smooth_grey_;
  cv::Mat box_sums_;
  cv::Mat spline_scratch_;
};

// One frame on its own. Throws std::invalid_argument as FramePreparer::prepare does.
PreparedFrame prepareFrame(const cv::Mat& image, const VoOptions& options);

}  // namespace tankside::core
