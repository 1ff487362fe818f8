#include "tankside/core/sim/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>

namespace tankside::core {

SensorNoise::SensorNoise(cv::Size frame_size, int channels, double sigma_dn, std::uint64_t seed)
    : frame_size_(frame_size) {
  if (channels != 1 && channels != 3) throw std::invalid_argument("SensorNoise: channels must be 1 or 3");
  if (!(sigma_dn >= 0.0 && sigma_dn < 100.0)) throw std::invalid_argument("SensorNoise: sigma_dn must be in [0, 100)");
  if (sigma_dn == 0.0) return;
  const int type = CV_MAKETYPE(CV_8U, channels);
  positive_.create(frame_size.height + kPadding, frame_size.width + kPadding, type);
  negative_.create(positive_.size(), type);
  SimRandom random(seed);
  for (int r = 0; r < positive_.rows; ++r) {
    auto* pos = positive_.ptr<std::uint8_t>(r);
    auto* neg = negative_.ptr<std::uint8_t>(r);
    for (int c = 0; c < positive_.cols * channels; ++c) {
      const long value = std::lround(sigma_dn * random.gaussian());
      pos[c] = static_cast<std::uint8_t>(std::clamp(value, 0L, 255L));
      neg[c] = static_cast<std::uint8_t>(std::clamp(-value, 0L, 255L));
    }
  }
}

void SensorNoise::apply(cv::Mat& image, SimRandom& random) const {
  if (positive_.empty()) return;
  if (image.size() != frame_size_ || image.type() != positive_.type()) {
    throw std::invalid_argument("SensorNoise: frame size or type differs from the table's");
  }
  const int dx = static_cast<int>(random.below(kPadding));
  const int dy = static_cast<int>(random.below(kPadding));
  const cv::Rect window(dx, dy, frame_size_.width, frame_size_.height);
  cv::add(image, positive_(window), image);
  cv::subtract(image, negative_(window), image);
}

}  // namespace tankside::core
