#include "tankside/core/vo/jpeg_noise.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "tankside/core/vo/laplacian_filter.h"

namespace tankside::core {

namespace {

constexpr int kBlock = 8;
constexpr int kMaxStep = 128;
constexpr int kMaxBlocks = 1200;
constexpr int kMinValued = 12;  // coefficients off zero needed to see a frequency's step

using BlockMatrix = Eigen::Matrix<double, kBlock, kBlock>;

// The orthonormal DCT-II matrix (JPEG's transform: its steps apply to these coefficients).
const BlockMatrix& dctMatrix() {
  static const BlockMatrix matrix = [] {
    BlockMatrix m;
    for (int k = 0; k < kBlock; ++k) {
      const double scale = k == 0 ? std::sqrt(1.0 / kBlock) : std::sqrt(2.0 / kBlock);
      for (int x = 0; x < kBlock; ++x) m(k, x) = scale * std::cos(CV_PI * (2 * x + 1) * k / (2.0 * kBlock));
    }
    return m;
  }();
  return matrix;
}

// Energy the preparation's filters leave of each unit basis block: the block alone in an
// empty frame, smoothed as the refined preparation smooths, then Table 1.
const BlockMatrix& preparedGain() {
  static const BlockMatrix gain = [] {
    BlockMatrix g;
    const BlockMatrix& c = dctMatrix();
    for (int u = 0; u < kBlock; ++u) {
      for (int v = 0; v < kBlock; ++v) {
        cv::Mat frame = cv::Mat::zeros(3 * kBlock, 3 * kBlock, CV_32F);
        for (int y = 0; y < kBlock; ++y) {
          for (int x = 0; x < kBlock; ++x) frame.at<float>(kBlock + y, kBlock + x) = static_cast<float>(c(v, y) * c(u, x));
        }
        cv::Mat smoothed;
        cv::GaussianBlur(frame, smoothed, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_CONSTANT);
        cv::Mat filtered;
        cv::filter2D(smoothed, filtered, CV_32F, tableOneKernel(), cv::Point(-1, -1), 0.0, cv::BORDER_CONSTANT);
        g(v, u) = cv::sum(filtered.mul(filtered))[0];
      }
    }
    return g;
  }();
  return gain;
}

// The largest step that the coefficients off zero lie on (within rounding of the decoded
// pixels), or 0.
int quantisationStep(const std::vector<double>& coefficients, int max_step = kMaxStep) {
  for (int step = max_step; step >= 2; --step) {
    const double tolerance = std::max(0.6, 0.15 * step);
    int valued = 0;
    int on_grid = 0;
    for (const double d : coefficients) {
      if (std::abs(d) < 0.5 * step) continue;
      ++valued;
      if (std::abs(d - step * std::round(d / step)) <= tolerance) ++on_grid;
    }
    if (valued >= kMinValued && on_grid >= 0.9 * valued) return step;
  }
  return 0;
}

// Mean squared rounding error of a frequency with `step`, from the share of its coefficients
// rounded to zero (a Laplacian of that share inside half a step) and step^2 / 12 for the rest.
double roundingError(const std::vector<double>& coefficients, int step) {
  const double half = 0.5 * step;
  std::size_t zero = 0;
  for (const double d : coefficients) zero += std::abs(d) < half ? 1 : 0;
  const double zero_share = static_cast<double>(zero) / static_cast<double>(coefficients.size());
  const double valued_error = step * step / 12.0;
  double zero_error = valued_error;
  if (zero_share > 0.0 && zero_share < 1.0) {
    // P(|x| < half) = 1 - exp(-half / b); E[x^2 | |x| < half] for that b.
    const double b = -half / std::log(1.0 - zero_share);
    const double e = std::exp(-half / b);
    zero_error = std::min(valued_error, (2.0 * b * b - e * (half * half + 2.0 * half * b + 2.0 * b * b)) / (1.0 - e));
  }
  return zero_share * zero_error + (1.0 - zero_share) * valued_error;
}

}  // namespace

double jpegPreparedNoiseVariance(const cv::Mat& grey) {
  CV_Assert(grey.type() == CV_8UC1);
  const int blocks_u = grey.cols / kBlock;
  const int blocks_v = grey.rows / kBlock;
  if (blocks_u < 2 || blocks_v < 2) return 0.0;
  const int total = blocks_u * blocks_v;
  const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(total) / kMaxBlocks))));
  const BlockMatrix& c = dctMatrix();
  const auto blockAt = [&](int bu, int bv, BlockMatrix& block) {
    for (int y = 0; y < kBlock; ++y) {
      const auto* row = grey.ptr<std::uint8_t>(bv * kBlock + y) + bu * kBlock;
      for (int x = 0; x < kBlock; ++x) block(y, x) = row[x] - 128.0;
    }
  };
  // A frame that never went through JPEG shows no grid in its lowest frequencies, whose steps
  // are the smallest and whose coefficients are seldom zero: those two alone decide whether
  // the whole transform is worth taking.
  BlockMatrix block;
  std::vector<double> lowest_u;
  std::vector<double> lowest_v;
  const int test_stride = 2 * stride;
  for (int bv = 0; bv < blocks_v; bv += test_stride) {
    for (int bu = 0; bu < blocks_u; bu += test_stride) {
      blockAt(bu, bv, block);
      lowest_u.push_back(c.row(0) * block * c.row(1).transpose());
      lowest_v.push_back(c.row(1) * block * c.row(0).transpose());
    }
  }
  // Their steps are at most 64 for any quality above 15.
  if (quantisationStep(lowest_u, 64) == 0 && quantisationStep(lowest_v, 64) == 0) return 0.0;
  std::array<std::vector<double>, kBlock * kBlock> coefficients;
  for (int bv = 0; bv < blocks_v; bv += stride) {
    for (int bu = 0; bu < blocks_u; bu += stride) {
      blockAt(bu, bv, block);
      const BlockMatrix d = c * block * c.transpose();
      for (int v = 0; v < kBlock; ++v) {
        for (int u = 0; u < kBlock; ++u) coefficients[static_cast<std::size_t>(v * kBlock + u)].push_back(d(v, u));
      }
    }
  }
  const BlockMatrix& gain = preparedGain();
  double variance = 0.0;
  for (int v = 0; v < kBlock; ++v) {
    for (int u = 0; u < kBlock; ++u) {
      if (u == 0 && v == 0) continue;  // the block means: their steps are small, Table 1 all but removes them
      const auto& values = coefficients[static_cast<std::size_t>(v * kBlock + u)];
      const int step = quantisationStep(values);
      if (step == 0) continue;
      variance += roundingError(values, step) * gain(v, u);
    }
  }
  // Each block's error spread over its 64 pixels.
  return variance / (kBlock * kBlock);
}

}  // namespace tankside::core
