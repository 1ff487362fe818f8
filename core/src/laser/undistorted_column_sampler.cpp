#include "tankside/core/laser/undistorted_column_sampler.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tankside::core {

UndistortedColumnSampler::UndistortedColumnSampler(const CameraModel& camera,
                                                   std::vector<double> columns_px, int row_begin,
                                                   int row_end)
    : size_(camera.intrinsics().width_px, camera.intrinsics().height_px),
      columns_px_(std::move(columns_px)),
      row_begin_(row_begin),
      row_end_(row_end) {
  if (row_end_ <= row_begin_) {
    throw std::invalid_argument("column sampler: empty row range [" + std::to_string(row_begin) +
                                ", " + std::to_string(row_end) + ")");
  }
  const int rows = rowCount();
  sources_.resize(columns_px_.size() * static_cast<std::size_t>(rows));
  inside_.resize(columns_px_.size());
  for (std::size_t c = 0; c < columns_px_.size(); ++c) {
    int first = -1;
    int last = -1;
    for (int r = 0; r < rows; ++r) {
      const Eigen::Vector2d ideal(columns_px_[c], static_cast<double>(row_begin_ + r));
      const Eigen::Vector2d d = camera.distortPoint(camera.idealPixelToNormalised(ideal));
      Source& s = sources_[c * static_cast<std::size_t>(rows) + static_cast<std::size_t>(r)];
      const double x0 = std::floor(d.x());
      const double y0 = std::floor(d.y());
      // Both neighbours must exist: the last row and column have no right or lower one.
      if (!(x0 >= 0.0 && y0 >= 0.0 && x0 + 1.0 < size_.width && y0 + 1.0 < size_.height)) continue;
      s.pixel = static_cast<std::int32_t>(y0) * size_.width + static_cast<std::int32_t>(x0);
      s.wx = static_cast<std::uint16_t>(std::lround((d.x() - x0) * 256.0));
      s.wy = static_cast<std::uint16_t>(std::lround((d.y() - y0) * 256.0));
      if (first < 0) first = r;
      last = r + 1;
    }
    // A sane lens maps a column to one connected curve, so the inside rows are contiguous;
    // a gap would only mark its remainder as outside.
    if (first < 0) {
      inside_[c] = {0, 0};
      continue;
    }
    int end = first;
    while (end < last && sources_[c * static_cast<std::size_t>(rows) + static_cast<std::size_t>(end)].pixel >= 0) ++end;
    inside_[c] = {first, end};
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
  const std::uint8_t* data = image.ptr<std::uint8_t>(0);
  const std::size_t stride = static_cast<std::size_t>(size_.width) * 3;
  const std::size_t rows = static_cast<std::size_t>(rowCount());
  out.assign(columns_px_.size() * rows, 0.0f);
  constexpr float kScale = 1.0f / 65536.0f;
  for (std::size_t c = 0; c < columns_px_.size(); ++c) {
    float* column = out.data() + c * rows;
    const Source* src = sources_.data() + c * rows;
    for (int r = inside_[c].first; r < inside_[c].second; ++r) {
      const Source& s = src[r];
      const std::uint8_t* p = data + static_cast<std::size_t>(s.pixel) * 3 + 1;
      const int wx = s.wx;
      const int wy = s.wy;
      const int top = p[0] * (256 - wx) + p[3] * wx;
      const int bottom = p[stride] * (256 - wx) + p[stride + 3] * wx;
      column[r] = static_cast<float>(top * (256 - wy) + bottom * wy) * kScale;
    }
  }
}

cv::Vec3f UndistortedColumnSampler::sampleBgr(const cv::Mat& bgr, int column, int row_index) const {
  if (column < 0 || column >= columnCount() || row_index < 0 || row_index >= rowCount()) {
    return cv::Vec3f(0.0f, 0.0f, 0.0f);
  }
  const Source& s = source(column, row_index);
  if (s.pixel < 0) return cv::Vec3f(0.0f, 0.0f, 0.0f);
  const int x = s.pixel % size_.width;
  const int y = s.pixel / size_.width;
  const float fx = s.wx / 256.0f;
  const float fy = s.wy / 256.0f;
  cv::Vec3f value;
  for (int ch = 0; ch < 3; ++ch) {
    const float a = bgr.ptr<std::uint8_t>(y)[3 * x + ch];
    const float b = bgr.ptr<std::uint8_t>(y)[3 * (x + 1) + ch];
    const float c = bgr.ptr<std::uint8_t>(y + 1)[3 * x + ch];
    const float d = bgr.ptr<std::uint8_t>(y + 1)[3 * (x + 1) + ch];
    value[ch] = (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
  }
  return value;
}

}  // namespace tankside::core
