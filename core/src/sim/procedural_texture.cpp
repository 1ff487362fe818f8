#include "tankside/core/sim/procedural_texture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "tankside/core/sim/sim_random.h"

namespace tankside::core {

namespace {

// Cells wider than this many texels are interpolated separably (see LatticeInterpolation).
constexpr int kLargestResizedCell = 128;

// Bicubic weights of the four neighbours at fraction t in [0, 1), as OpenCV's resize takes
// them (the convolution kernel with a = -0.75).
void cubicWeights(float t, float w[4]) {
  constexpr float a = -0.75f;
  w[0] = ((a * (t + 1) - 5 * a) * (t + 1) + 8 * a) * (t + 1) - 4 * a;
  w[1] = ((a + 2) * t - (a + 3)) * t * t + 1;
  w[2] = ((a + 2) * (1 - t) - (a + 3)) * (1 - t) * (1 - t) + 1;
  w[3] = 1.f - w[0] - w[1] - w[2];
}

// The lattice resized across to every texel column (rows stay lattice rows: a resize with a
// vertical scale of one is exact), then each kept row interpolated from its four lattice
// rows, with the lattice's edge rows repeated beyond it as resize does.
cv::Mat separableLattice(const cv::Mat& lattice, int cell, cv::Size size) {
  cv::Mat across;
  cv::resize(lattice, across, cv::Size(lattice.cols * cell, lattice.rows), 0, 0, cv::INTER_CUBIC);
  cv::Mat out(size, CV_16SC1);
  const double scale = 1.0 / cell;
  for (int y = 0; y < size.height; ++y) {
    float fy = static_cast<float>((y + 0.5) * scale - 0.5);
    const int iy = static_cast<int>(std::floor(fy));
    fy -= static_cast<float>(iy);
    float w[4];
    cubicWeights(fy, w);
    const float* rows[4];
    for (int k = 0; k < 4; ++k) rows[k] = across.ptr<float>(std::clamp(iy - 1 + k, 0, lattice.rows - 1));
    auto* o = out.ptr<std::int16_t>(y);
    for (int x = 0; x < size.width; ++x) {
      const float v = w[0] * rows[0][x] + w[1] * rows[1][x] + w[2] * rows[2][x] + w[3] * rows[3][x];
      o[x] = cv::saturate_cast<std::int16_t>(v);
    }
  }
  return out;
}

}  // namespace

cv::Mat latticeNoise(cv::Size size, double cell_px, double amplitude, std::uint64_t seed,
                     LatticeInterpolation interpolation) {
  if (!(cell_px >= 1.0)) throw std::invalid_argument("latticeNoise: cell_px must be at least 1");
  // A whole number of texels per cell keeps band-wise interpolation exactly seamless.
  const int cell = static_cast<int>(std::lround(cell_px));
  const int lattice_cols = (size.width + cell - 1) / cell + 2;
  const int lattice_rows = (size.height + cell - 1) / cell + 2;
  cv::Mat lattice(lattice_rows, lattice_cols, CV_32FC1);
  SimRandom random(seed);
  for (int r = 0; r < lattice_rows; ++r) {
    auto* row = lattice.ptr<float>(r);
    for (int c = 0; c < lattice_cols; ++c) {
      row[c] = static_cast<float>(amplitude * (2.0 * random.uniform() - 1.0));
    }
  }
  if (interpolation == LatticeInterpolation::kSeparable ||
      (interpolation == LatticeInterpolation::kAuto && cell > kLargestResizedCell)) {
    return separableLattice(lattice, cell, size);
  }
  // Resizing the small lattice is the fast way to interpolate it; float keeps the octave
  // smooth, and only the visible part is converted to 16 bits.
  const cv::Size big(lattice_cols * cell, lattice_rows * cell);
  cv::Mat out(size, CV_16SC1);
  const int band_rows = 1024;
  if (static_cast<double>(big.area()) * 4.0 < 64e6) {
    cv::Mat smooth;
    cv::resize(lattice, smooth, big, 0, 0, cv::INTER_CUBIC);
    smooth(cv::Rect(0, 0, size.width, size.height)).convertTo(out, CV_16S);
    return out;
  }
  // Large floors: interpolate band by band so the float intermediate stays small. Each band
  // resizes the lattice rows it needs with the same scale, so the bands join seamlessly.
  for (int y0 = 0; y0 < size.height; y0 += band_rows) {
    const int rows = std::min(band_rows, size.height - y0);
    const int first = std::max(0, y0 / cell - 2);
    const int last = std::min(lattice_rows, (y0 + rows) / cell + 3);
    cv::Mat part;
    cv::resize(lattice.rowRange(first, last), part, cv::Size(big.width, (last - first) * cell), 0, 0,
               cv::INTER_CUBIC);
    const int offset = y0 - first * cell;
    part(cv::Rect(0, offset, size.width, rows)).convertTo(out.rowRange(y0, y0 + rows), CV_16S);
  }
  return out;
}

cv::Mat grainNoise(cv::Size size, double amplitude, std::uint64_t seed) {
  cv::Mat out(size, CV_16SC1);
  std::mt19937_64 engine(seed);
  const double scale = amplitude / 255.0;
  for (int r = 0; r < size.height; ++r) {
    auto* row = out.ptr<std::int16_t>(r);
    int c = 0;
    while (c < size.width) {
      std::uint64_t bits = engine();
      // Four texels per draw: the difference of two random bytes is triangular.
      for (int k = 0; k < 4 && c < size.width; ++k, ++c) {
        const int a = static_cast<int>(bits & 0xff);
        const int b = static_cast<int>((bits >> 8) & 0xff);
        bits >>= 16;
        row[c] = static_cast<std::int16_t>(std::lround((a - b) * scale));
      }
    }
  }
  return out;
}

}  // namespace tankside::core
