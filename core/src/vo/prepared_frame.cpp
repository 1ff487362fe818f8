#include "tankside/core/vo/prepared_frame.h"

#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "tankside/core/vo/cubic_spline_image.h"
#include "tankside/core/vo/jpeg_noise.h"
#include "tankside/core/vo/laplacian_filter.h"

namespace tankside::core {

namespace {

// Enough pixels for a template and a search around it at the resampled resolution.
constexpr int kMinResampledSide = 16;

// Immerkaer's estimator: the kernel [1 -2 1; -2 4 -2; 1 -2 1] leaves 36 sigma^2 of white noise
// and nothing of a plane; sigma = sqrt(pi / 2) / 6 * mean |response|.
double measuredNoise(const cv::Mat& grey) {
  double sum = 0.0;
  long count = 0;
  for (int v = 1; v + 1 < grey.rows; v += 2) {
    const auto* up = grey.ptr<std::uint8_t>(v - 1);
    const auto* row = grey.ptr<std::uint8_t>(v);
    const auto* down = grey.ptr<std::uint8_t>(v + 1);
    for (int u = 1; u + 1 < grey.cols; u += 2) {
      const int response = up[u - 1] - 2 * up[u] + up[u + 1] - 2 * row[u - 1] + 4 * row[u] - 2 * row[u + 1] +
                           down[u - 1] - 2 * down[u] + down[u + 1];
      sum += std::abs(response);
      ++count;
    }
  }
  return count > 0 ? std::sqrt(0.5 * CV_PI) / 6.0 * sum / static_cast<double>(count) : 0.0;
}

}  // namespace

void FramePreparer::prepare(const cv::Mat& image, PreparedFrame& frame) {
  const cv::Mat grey = toGrey(image);
  const int factor = options_.resample_factor;
  if (grey.cols / factor < kMinResampledSide || grey.rows / factor < kMinResampledSide) {
    throw std::invalid_argument(
        "visual odometry: a " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
        " image is too small for resample factor " + std::to_string(factor) + " (needs " +
        std::to_string(kMinResampledSide * factor) + " px a side)");
  }
  frame.size = grey.size();
  frame.resample_factor = factor;
  if (options_.method == VoMethod::kPaper) {
    frame.smoothed.release();
    frame.spline.release();
    frame.noise_dn = 0.0;
    frame.jpeg_noise_var = 0.0;
    laplacianOfTableOne(grey, frame.filtered, box_sums_);
  } else {
    // The Laplacian's response is a pixel wide; smoothed with a sigma-1 Gaussian its spline
    // interpolation and its gradient follow the image between pixels. The two filters
    // commute, so the grey image is smoothed first, where it is cheapest; the resampled copy
    // is taken from the same image.
    frame.noise_dn = options_.noiseSetsThreshold() ? measuredNoise(grey) : 0.0;
    frame.jpeg_noise_var = options_.noiseSetsThreshold() ? jpegPreparedNoiseVariance(grey) : 0.0;
    cv::GaussianBlur(grey, smooth_grey_, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_REFLECT_101);
    laplacianOfTableOne(smooth_grey_, frame.filtered, box_sums_);
    frame.smoothed = frame.filtered;
    cubicSplineCoefficients(frame.smoothed, frame.spline, spline_scratch_);  // where the alignment samples it
  }
  resampleByFactor(frame.filtered, factor, frame.resampled);
}

PreparedFrame prepareFrame(const cv::Mat& image, const VoOptions& options) {
  PreparedFrame frame;
  FramePreparer(options).prepare(image, frame);
  return frame;
}

PreparedFrame clonePreparedFrame(const PreparedFrame& frame) {
  PreparedFrame copy;
  copy.size = frame.size;
  copy.filtered = frame.filtered.clone();
  copy.resampled = frame.resampled.clone();
  copy.smoothed = frame.smoothed.clone();
  copy.spline = frame.spline.clone();
  copy.resample_factor = frame.resample_factor;
  copy.noise_dn = frame.noise_dn;
  copy.jpeg_noise_var = frame.jpeg_noise_var;
  return copy;
}

}  // namespace tankside::core
