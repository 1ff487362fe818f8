#pragma once
// The noise a JPEG compression left in a frame, as the visual odometry's correlation sees it.
//
// JPEG rounds each 8x8 block's DCT coefficients to multiples of a step per frequency; the
// decoded frame keeps that grid (every coefficient of a frequency lies near a multiple of one
// step), which is how the step is found again from the frame alone. The rounding error of a
// frequency is about step^2 / 12 for coefficients that kept a value, and for those rounded to
// zero the second moment of a Laplacian fitted to how many were. Each frequency's error is then
// carried through the preparation's filters (the sigma-1 Gaussian and Table 1) exactly, by
// filtering its basis block. The sensor noise estimator (prepared_frame.h) looks at the finest
// scale, which JPEG removes first, so it misses this error where the correlation is made.
//
// Pixels: the JPEG block grid starts at the frame's top-left corner (a frame cut from a larger
// JPEG at another offset shows no grid, and 0 is returned).

#include <opencv2/core/mat.hpp>

namespace tankside::core {

// Variance of the JPEG error in the prepared frame (Table 1 units squared, per pixel), of an
// 8-bit grey frame; 0 when no quantisation grid is found.
double jpegPreparedNoiseVariance(const cv::Mat& grey);

}  // namespace tankside::core
