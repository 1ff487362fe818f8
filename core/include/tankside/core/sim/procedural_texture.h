#pragma once
// Building blocks for the simulator's procedural textures (floor concrete, tank walls).
//
// All fields are CV_16SC1 so that several octaves add up with cv::add without the memory of
// a float image the size of a whole tank floor. Deterministic per seed.

#include <cstdint>

#include <opencv2/core/mat.hpp>

namespace tankside::core {

// How latticeNoise interpolates its lattice. Both give the same bicubic surface (to one unit
// of the 16-bit result, from float rounding): kResize has OpenCV resize the lattice band by
// band, which for a cell of c texels computes about 5 c rows for every band it keeps, so
// large cells (a metre-wide gain field) cost far more than the texels they give; kSeparable
// resizes the lattice across once and interpolates down each column only at the rows kept.
// kAuto takes kResize for small cells and kSeparable for large ones.
enum class LatticeInterpolation { kAuto, kResize, kSeparable };

// Value noise: random lattice values, uniform in [-amplitude, amplitude], every cell_px
// texels, interpolated bicubically. cell_px >= 1.
cv::Mat latticeNoise(cv::Size size, double cell_px, double amplitude, std::uint64_t seed,
                     LatticeInterpolation interpolation = LatticeInterpolation::kAuto);

// Independent per-texel noise with a triangular distribution in [-amplitude, amplitude]
// (standard deviation amplitude / sqrt(6)).
cv::Mat grainNoise(cv::Size size, double amplitude, std::uint64_t seed);

}  // namespace tankside::core
