#include "tankside/core/vo/laplacian_filter.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace tankside::core {

cv::Mat tableOneKernel() {
  cv::Mat kernel(kLaplacianKernelSize, kLaplacianKernelSize, CV_32F, cv::Scalar(-1.0f));
  kernel.at<float>(kLaplacianKernelSize / 2, kLaplacianKernelSize / 2) = 48.0f;
  return kernel;
}

cv::Mat toGrey(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("visual odometry: the image is empty");
  if (image.depth() != CV_8U) {
    throw std::invalid_argument("visual odometry: images must be 8-bit, not depth " +
                                std::to_string(image.depth()));
  }
  cv::Mat grey;
  switch (image.channels()) {
    case 1:
      return image;
    case 3:
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      return grey;
    case 4:
      cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
      return grey;
    default:
      throw std::invalid_argument("visual odometry: images must be grey, BGR or BGRA, not " +
                                  std::to_string(image.channels()) + " channels");
  }
}

cv::Mat laplacianOfTableOne(const cv::Mat& grey) {
  cv::Mat filtered;
  cv::Mat box_sums;
  laplacianOfTableOne(grey, filtered, box_sums);
  return filtered;
}

void laplacianOfTableOne(const cv::Mat& grey, cv::Mat& filtered, cv::Mat& box_sums) {
  CV_Assert(grey.type() == CV_8UC1);
  // 49 * 255 fits 16 bits: the unnormalised box sum stays in integers, exactly.
  cv::boxFilter(grey, box_sums, CV_16U, cv::Size(kLaplacianKernelSize, kLaplacianKernelSize),
                cv::Point(-1, -1), false, cv::BORDER_REFLECT_101);
  filtered.create(grey.size(), CV_32F);
  constexpr int kCentreWeight = kLaplacianKernelSize * kLaplacianKernelSize;
  for (int v = 0; v < grey.rows; ++v) {
    const auto* g = grey.ptr<std::uint8_t>(v);
    const auto* b = box_sums.ptr<std::uint16_t>(v);
    auto* f = filtered.ptr<float>(v);
    for (int u = 0; u < grey.cols; ++u) f[u] = static_cast<float>(kCentreWeight * g[u] - b[u]);
  }
}

cv::Mat resampleByFactor(const cv::Mat& image, int factor) {
  if (factor == 1) return image;
  cv::Mat resampled;
  resampleByFactor(image, factor, resampled);
  return resampled;
}

void resampleByFactor(const cv::Mat& image, int factor, cv::Mat& resampled) {
  if (factor < 1) throw std::invalid_argument("visual odometry: resample factor must be >= 1");
  const cv::Size size(image.cols / factor, image.rows / factor);
  if (size.width < 1 || size.height < 1) {
    throw std::invalid_argument("visual odometry: a " + std::to_string(image.cols) + "x" +
                                std::to_string(image.rows) + " image is too small to resample by " +
                                std::to_string(factor));
  }
  if (factor == 1) {
    image.copyTo(resampled);
    return;
  }
  const cv::Mat cropped = image(cv::Rect(0, 0, size.width * factor, size.height * factor));
  cv::resize(cropped, resampled, size, 0.0, 0.0, cv::INTER_AREA);
}

}  // namespace tankside::core
