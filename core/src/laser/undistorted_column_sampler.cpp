#include "tankside/core/laser/undistorted_column_sampler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tankside::core {

UndistortedColumnSampler::UndistortedColumnSampler(const CameraModel& camera,
                                                   std::vector<double> columns_px, int row_begin,
                                                   int row_end, int group_size)
    : size_(camera.intrinsics().width_px, camera.intrinsics().height_px),
      group_size_(group_size),
      row_begin_(row_begin),
      row_end_(row_end) {
  if (row_end_ <= row_begin_) {
    throw std::invalid_argument("column sampler: empty row range [" + std::to_string(row_begin) +
                                ", " + std::to_string(row_end) + ")");
  }
  if (group_size < 1 || columns_px.size() % static_cast<std::size_t>(group_size) != 0) {
    throw std::invalid_argument("column sampler: " + std::to_string(columns_px.size()) +
                                " columns do not form groups of " + std::to_string(group_size));
  }
  const int rows = rowCount();
  const std::size_t profiles = columns_px.size() / static_cast<std::size_t>(group_size);
  sources_.resize(columns_px.size() * static_cast<std::size_t>(rows));
  inside_.assign(profiles, {0, 0});
  for (std::size_t p = 0; p < profiles; ++p) {
    // The longest run of rows where every column of the group has its source inside. A sane
    // lens maps a column to one connected curve, so there is one such run.
    int run_first = 0;
    int best_first = 0;
    int best_last = 0;
    for (int r = 0; r < rows; ++r) {
      bool all_inside = true;
      for (int c = 0; c < group_size; ++c) {
        const double u = columns_px[p * static_cast<std::size_t>(group_size) + static_cast<std::size_t>(c)];
        const Eigen::Vector2d ideal(u, static_cast<double>(row_begin_ + r));
        const Eigen::Vector2d d = camera.distortPoint(camera.idealPixelToNormalised(ideal));
        Source& s = sources_[(p * static_cast<std::size_t>(rows) + static_cast<std::size_t>(r)) *
                                 static_cast<std::size_t>(group_size) + static_cast<std::size_t>(c)];
        const double x0 = std::floor(d.x());
        const double y0 = std::floor(d.y());
        // Both neighbours must exist: the last row and column have no right or lower one.
        if (!(x0 >= 0.0 && y0 >= 0.0 && x0 + 1.0 < size_.width && y0 + 1.0 < size_.height)) {
          all_inside = false;
          continue;
        }
        s.pixel = static_cast<std::int32_t>(y0) * size_.width + static_cast<std::int32_t>(x0);
        s.wx = static_cast<std::uint16_t>(std::lround((d.x() - x0) * 256.0));
        s.wy = static_cast<std::uint16_t>(std::lround((d.y() - y0) * 256.0));
      }
      if (!all_inside) {
        run_first = r + 1;
        continue;
      }
      if (r + 1 - run_first > best_last - best_first) {
        best_first = run_first;
        best_last = r + 1;
      }
    }
    inside_[p] = {best_first, best_last};
  }
}

void UndistortedColumnSampler::checkFrame(const cv::Mat& bgr) const {
  if (bgr.type() != CV_8UC3) {
    throw std::invalid_argument("the frame is not 8-bit BGR (OpenCV type " + std::to_string(bgr.type()) + ")");
  }
  if (bgr.size() != size_) {
    throw std::invalid_argument("the frame is " + std::to_string(bgr.cols) + "x" +
                                std::to_string(bgr.rows) + " but the calibration is for " +
                                std::to_string(size_.width) + "x" + std::to_string(size_.height));
  }
}

void UndistortedColumnSampler::sampleGreen(const cv::Mat& bgr, std::vector<float>& out) const {
  checkFrame(bgr);
  const cv::Mat image = bgr.isContinuous() ? bgr : bgr.clone();
  const std::uint8_t* data = image.ptr<std::uint8_t>(0) + 1;  // the green of pixel 0
  const std::size_t stride = static_cast<std::size_t>(size_.width) * 3;
  const std::size_t rows = static_cast<std::size_t>(rowCount());
  out.resize(inside_.size() * rows);
  const float scale = 1.0f / (65536.0f * static_cast<float>(group_size_));
  for (std::size_t p = 0; p < inside_.size(); ++p) {
    float* profile = out.data() + p * rows;
    const auto [first, last] = inside_[p];
    std::fill(profile, profile + first, 0.0f);
    std::fill(profile + last, profile + rows, 0.0f);
    const Source* src = sources(static_cast<int>(p), first);
    for (int r = first; r < last; ++r) {
      int sum = 0;
      for (int c = 0; c < group_size_; ++c, ++src) {
        const std::uint8_t* q = data + static_cast<std::size_t>(src->pixel) * 3;
        const int wx = src->wx;
        const int top = q[0] * (256 - wx) + q[3] * wx;
        const int bottom = q[stride] * (256 - wx) + q[stride + 3] * wx;
        sum += top * (256 - src->wy) + bottom * src->wy;
      }
      profile[r] = static_cast<float>(sum) * scale;
    }
  }
}

cv::Vec3f UndistortedColumnSampler::sampleBgr(const cv::Mat& bgr, int profile, int row_index) const {
  cv::Vec3f value(0.0f, 0.0f, 0.0f);
  if (profile < 0 || profile >= columnCount() || row_index < 0 || row_index >= rowCount()) return value;
  const Source* src = sources(profile, row_index);
  for (int c = 0; c < group_size_; ++c, ++src) {
    if (src->pixel < 0) return cv::Vec3f(0.0f, 0.0f, 0.0f);
    const int x = src->pixel % size_.width;
    const int y = src->pixel / size_.width;
    const float fx = src->wx / 256.0f;
    const float fy = src->wy / 256.0f;
    const std::uint8_t* top = bgr.ptr<std::uint8_t>(y) + 3 * x;
    const std::uint8_t* bottom = bgr.ptr<std::uint8_t>(y + 1) + 3 * x;
    for (int ch = 0; ch < 3; ++ch) {
      value[ch] += (top[ch] * (1 - fx) + top[ch + 3] * fx) * (1 - fy) + (bottom[ch] * (1 - fx) + bottom[ch + 3] * fx) * fy;
    }
  }
  return value / static_cast<float>(group_size_);
}

}  // namespace tankside::core
