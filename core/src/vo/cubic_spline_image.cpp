#include "tankside/core/vo/cubic_spline_image.h"

#include <algorithm>
#include <cmath>

namespace tankside::core {
namespace {

// The cubic B-spline's pole and the number of terms after which its powers are negligible
// in float (|z|^k < 1e-8).
const double kPole = std::sqrt(3.0) - 2.0;
constexpr int kStartTerms = 14;

// In place along every column, a whole row at a time (contiguous, so it vectorises):
// causal then anti-causal recursion with mirrored boundaries (Unser's prefilter), without
// its gain of 6.
void prefilterColumns(cv::Mat& c) {
  const float z = static_cast<float>(kPole);
  const int n = c.rows;
  const int width = c.cols;
  if (n < 2) return;
  float* first = c.ptr<float>(0);
  float zk = z;
  for (int k = 1; k < std::min(n, kStartTerms); ++k, zk *= z) {
    const float* row = c.ptr<float>(k);
    for (int u = 0; u < width; ++u) first[u] += zk * row[u];
  }
  for (int k = 1; k < n; ++k) {
    float* row = c.ptr<float>(k);
    const float* above = c.ptr<float>(k - 1);
    for (int u = 0; u < width; ++u) row[u] += z * above[u];
  }
  float* last = c.ptr<float>(n - 1);
  const float* before_last = c.ptr<float>(n - 2);
  const float end_gain = z / (z * z - 1.0f);
  for (int u = 0; u < width; ++u) last[u] = end_gain * (last[u] + z * before_last[u]);
  for (int k = n - 2; k >= 0; --k) {
    float* row = c.ptr<float>(k);
    const float* below = c.ptr<float>(k + 1);
    for (int u = 0; u < width; ++u) row[u] = z * (below[u] - row[u]);
  }
}

inline void splineWeights(float f, float w[4]) {
  const float g = 1.0f - f;
  const float f2 = f * f;
  const float f3 = f2 * f;
  w[0] = g * g * g / 6.0f;
  w[1] = (3.0f * f3 - 6.0f * f2 + 4.0f) / 6.0f;
  w[2] = (-3.0f * f3 + 3.0f * f2 + 3.0f * f + 1.0f) / 6.0f;
  w[3] = f3 / 6.0f;
}

}  // namespace

void cubicSplineCoefficients(const cv::Mat& image, cv::Mat& coefficients, cv::Mat& scratch) {
  CV_Assert(image.type() == CV_32FC1);
  // Along the rows as along the columns of the transpose: the recursion then runs down
  // contiguous rows instead of along each row one sample at a time.
  cv::transpose(image, scratch);
  prefilterColumns(scratch);
  cv::transpose(scratch, coefficients);
  prefilterColumns(coefficients);
  coefficients *= 36.0;  // the two passes' gain of 6 each
}

void cubicSplineCoefficients(const cv::Mat& image, cv::Mat& coefficients) {
  cv::Mat scratch;
  cubicSplineCoefficients(image, coefficients, scratch);
}

bool sampleCubicSpline(const cv::Mat& coefficients, float u, float v, float& value) {
  if (!(u >= 1.0f && v >= 1.0f && u < coefficients.cols - 2 && v < coefficients.rows - 2)) return false;
  const int u0 = static_cast<int>(u);
  const int v0 = static_cast<int>(v);
  float wu[4];
  float wv[4];
  splineWeights(u - static_cast<float>(u0), wu);
  splineWeights(v - static_cast<float>(v0), wv);
  float sum = 0.0f;
  for (int j = 0; j < 4; ++j) {
    const float* row = coefficients.ptr<float>(v0 - 1 + j) + (u0 - 1);
    sum += wv[j] * (wu[0] * row[0] + wu[1] * row[1] + wu[2] * row[2] + wu[3] * row[3]);
  }
  value = sum;
  return true;
}

}  // namespace tankside::core
