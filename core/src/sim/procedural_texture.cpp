#include "tankside/core/sim/procedural_texture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "tankside/core/sim/sim_random.h"

namespace tankside::core {

cv::Mat latticeNoise(cv::Size size, double cell_px, double amplitude, std::uint64_t seed) {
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
