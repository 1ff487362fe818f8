#pragma once
// Building blocks for the simulator's procedural textures (floor concrete, tank walls).
//
// All fields are CV_16SC1 so that several octaves add up with cv::add without the memory of
// a float image the size of a whole tank floor. Deterministic per seed.

#include <cstdint>

#include <opencv2/core/mat.hpp>

namespace tankside::core {

// Value noise: random lattice values, uniform in [-amplitude, amplitude], every cell_px
// texels, interpolated bicubically. cell_px >= 1.
cv::Mat latticeNoise(cv::Size size, double cell_px, double amplitude, std::uint64_t seed);

// Independent per-texel noise with a triangular distribution in [-amplitude, amplitude]
// (standard deviation amplitude / sqrt(6)).
cv::Mat grainNoise(cv::Size size, double amplitude, std::uint64_t seed);

}  // namespace tankside::core
