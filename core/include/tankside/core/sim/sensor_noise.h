#pragma once
// Per-pixel Gaussian sensor noise for 8-bit frames, fast enough for 30 Hz rendering.
//
// Drawing a fresh Gaussian per pixel and channel costs more than rendering the frame, so the
// noise is drawn once into a table a little larger than a frame; each frame adds a window of
// it at a random offset (saturating, in 8 bits). Offsets differ from frame to frame, so
// consecutive frames carry unrelated noise.

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "tankside/core/sim/sim_random.h"

namespace tankside::core {

class SensorNoise {
 public:
  SensorNoise() = default;
  // For frames of `frame_size` and `channels` (1 or 3); sigma_dn >= 0 in 8-bit counts.
  SensorNoise(cv::Size frame_size, int channels, double sigma_dn, std::uint64_t seed);

  // Adds noise to `image` (CV_8UC1 or CV_8UC3 of the configured size). No-op for sigma 0.
  void apply(cv::Mat& image, SimRandom& random) const;

 private:
  static constexpr int kPadding = 192;
  cv::Size frame_size_;
  cv::Mat positive_;  // max(noise, 0)
  cv::Mat negative_;  // max(-noise, 0)
};

}  // namespace tankside::core
