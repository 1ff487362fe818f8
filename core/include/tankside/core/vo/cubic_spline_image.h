#pragma once
// An image as a cubic B-spline, for sampling between pixels without a bias that depends on
// where between them.
//
// Linear (and Keys cubic) interpolation leaves an error with a term odd about the half pixel,
// phi (1 - phi) (1 - 2 phi) f''' / 6 for linear; an alignment that samples one frame at the
// warped positions of the other converges where that error correlates with the gradient,
// up to ~0.016 px off on the simulator's floor at shifts of k + 0.2 px, so that a steady
// cruise drifts in scale. The interpolating cubic B-spline is fourth-order accurate and has
// no such term (measured: <= 0.001 px at every fraction).

#include <opencv2/core.hpp>

namespace tankside::core {

// The spline's coefficients of a CV_32FC1 image (a recursive prefilter along rows, then
// columns, mirrored at the borders), into `coefficients` (reused when it fits).
void cubicSplineCoefficients(const cv::Mat& image, cv::Mat& coefficients);
// The same with a caller's scratch buffer (the transposed image), so that a stream of equally
// sized frames allocates nothing.
void cubicSplineCoefficients(const cv::Mat& image, cv::Mat& coefficients, cv::Mat& scratch);

// The spline at (u, v), full-resolution pixels; false where its sixteen taps leave the image
// (u or v within one pixel of the first, or two of the last, row or column).
bool sampleCubicSpline(const cv::Mat& coefficients, float u, float v, float& value);

}  // namespace tankside::core
