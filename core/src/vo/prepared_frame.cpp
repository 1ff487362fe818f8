#include "tankside/core/vo/prepared_frame.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "tankside/core/vo/laplacian_filter.h"

namespace tankside::core {

namespace {

// Enough pixels for a template and a search around it at the resampled resolution.
constexpr int kMinResampledSide = 16;

}  // namespace

PreparedFrame prepareFrame(const cv::Mat& image, const VoOptions& options) {
  const cv::Mat grey = toGrey(image);
  const int factor = options.resample_factor;
  if (grey.cols / factor < kMinResampledSide || grey.rows / factor < kMinResampledSide) {
    throw std::invalid_argument(
        "visual odometry: a " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
        " image is too small for resample factor " + std::to_string(factor) + " (needs " +
        std::to_string(kMinResampledSide * factor) + " px a side)");
  }
  PreparedFrame frame;
  frame.size = grey.size();
  frame.resample_factor = factor;
  if (options.method == VoMethod::kPaper) {
    frame.filtered = laplacianOfTableOne(grey);
    frame.resampled = resampleByFactor(frame.filtered, factor);
  } else {
    // The Laplacian's response is a pixel wide; smoothed with a sigma-1 Gaussian its bilinear
    // interpolation and its gradient follow the image between pixels. The two filters
    // commute, so the grey image is smoothed first, where it is cheapest; the resampled copy
    // is taken from the same image.
    cv::Mat smooth_grey;
    cv::GaussianBlur(grey, smooth_grey, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_REFLECT_101);
    frame.smoothed = laplacianOfTableOne(smooth_grey);
    frame.filtered = frame.smoothed;
    frame.resampled = resampleByFactor(frame.smoothed, factor);
  }
  return frame;
}

}  // namespace tankside::core
