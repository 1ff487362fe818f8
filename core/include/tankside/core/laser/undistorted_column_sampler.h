#pragma once
// Samples chosen columns of the undistorted image straight from the distorted frame.
//
// The rangefinder looks at a few columns per segment (seed paper section 3.4.3), so instead
// of undistorting the whole frame with cv::remap and reading a few columns of the result, the
// distorted source position of every pixel it will read is computed once per camera and the
// value interpolated bilinearly on the fly: the same numbers remap would give there, for a
// small fraction of its work.

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "tankside/core/camera/camera_model.h"

namespace tankside::core {

class UndistortedColumnSampler {
 public:
  UndistortedColumnSampler() = default;
  // Undistorted columns `columns_px` (fractional allowed), undistorted rows
  // [row_begin, row_end). Throws std::invalid_argument for an empty or inverted row range.
  UndistortedColumnSampler(const CameraModel& camera, std::vector<double> columns_px,
                           int row_begin, int row_end);

  int columnCount() const { return static_cast<int>(columns_px_.size()); }
  int rowBegin() const { return row_begin_; }
  int rowEnd() const { return row_end_; }
  int rowCount() const { return row_end_ - row_begin_; }
  double columnPx(int column) const { return columns_px_[static_cast<std::size_t>(column)]; }
  // The rows of a column whose source lies inside the distorted image: [first, last), as
  // indices from rowBegin(). Empty (first == last) when none does.
  int firstInside(int column) const { return inside_[static_cast<std::size_t>(column)].first; }
  int lastInside(int column) const { return inside_[static_cast<std::size_t>(column)].second; }

  // The green channel of an 8-bit BGR frame of the camera's size along every column:
  // out[column * rowCount() + row], 0 where the source is outside the image. Throws
  // std::invalid_argument for another size or type.
  void sampleGreen(const cv::Mat& bgr, std::vector<float>& out) const;
  // All three channels (B, G, R) at one sample, for the few places that need colour.
  cv::Vec3f sampleBgr(const cv::Mat& bgr, int column, int row_index) const;

  void checkFrame(const cv::Mat& bgr) const;

 private:
  // Bilinear source of one sample: the top-left pixel and 8-bit fractional weights.
  struct Source {
    std::int32_t pixel = -1;  // y * width + x of the top-left neighbour, -1 outside
    std::uint16_t wx = 0;     // 0..256
    std::uint16_t wy = 0;
  };
  const Source& source(int column, int row_index) const {
    return sources_[static_cast<std::size_t>(column) * static_cast<std::size_t>(rowCount()) +
                    static_cast<std::size_t>(row_index)];
  }

  cv::Size size_;
  std::vector<double> columns_px_;
  int row_begin_ = 0;
  int row_end_ = 0;
  std::vector<Source> sources_;
  std::vector<std::pair<int, int>> inside_;
};

}  // namespace tankside::core
