#pragma once
// The seed paper's preprocessing (section 4.1): greyscale, the 7x7 Laplacian approximation
// kernel of Table 1 (eq. 11), and resampling to a lower resolution.
//
// Table 1 is -1 everywhere and 48 at the centre, that is 49 * centre minus the 7x7 box sum,
// so a box filter computes it in constant time per pixel whatever the kernel size. Borders
// are reflected (OpenCV's BORDER_REFLECT_101), as cv::filter2D does by default.

#include <opencv2/core/mat.hpp>

namespace tankside::core {

inline constexpr int kLaplacianKernelSize = 7;

// Table 1 as written: a 7x7 CV_32F kernel.
cv::Mat tableOneKernel();

// 8-bit grey from an 8-bit grey, BGR or BGRA image. Throws std::invalid_argument for an
// empty image or another pixel type.
cv::Mat toGrey(const cv::Mat& image);

// Table 1 applied to an 8-bit grey image: CV_32F, 49 * I - box7(I).
cv::Mat laplacianOfTableOne(const cv::Mat& grey);
// The same into `filtered`, with `box_sums` as workspace; both keep their buffers from one
// frame to the next when the size does not change.
void laplacianOfTableOne(const cv::Mat& grey, cv::Mat& filtered, cv::Mat& box_sums);

// Averages factor x factor blocks (area resampling); the size is rounded down.
cv::Mat resampleByFactor(const cv::Mat& image, int factor);
void resampleByFactor(const cv::Mat& image, int factor, cv::Mat& resampled);

}  // namespace tankside::core
