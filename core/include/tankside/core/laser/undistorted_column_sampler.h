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
  // [row_begin, row_end). Each run of `group_size` consecutive columns is read as one
  // profile, their average (a profile a few pixels wide has less noise than one pixel's).
  // Throws std::invalid_argument for an empty row range or a column count that is not a
  // multiple of group_size.
  UndistortedColumnSampler(const CameraModel& camera, std::vector<double> columns_px,
                           int row_begin, int row_end, int group_size = 1);

  // Profiles, i.e. column groups.
  int columnCount() const { return static_cast<int>(inside_.size()); }
  int groupSize() const { return group_size_; }
  int rowBegin() const { return row_begin_; }
  int rowEnd() const { return row_end_; }
  int rowCount() const { return row_end_ - row_begin_; }
  // The rows of a profile whose sources all lie inside the distorted image: [first, last),
  // as indices from rowBegin(). Empty (first == last) when none does.
  int firstInside(int column) const { return inside_[static_cast<std::size_t>(column)].first; }
  int lastInside(int column) const { return inside_[static_cast<std::size_t>(column)].second; }

  // The green channel of an 8-bit BGR frame of the camera's size along every profile:
  // out[profile * rowCount() + row], 0 outside [firstInside, lastInside). Throws
  // std::invalid_argument for another size or type.
  void sampleGreen(const cv::Mat& bgr, std::vector<float>& out) const;
  // All three channels (B, G, R) of one profile at one row, for the few places that need
  // colour; 0 outside the image.
  cv::Vec3f sampleBgr(const cv::Mat& bgr, int profile, int row_index) const;

  void checkFrame(const cv::Mat& bgr) const;

 private:
  // Bilinear source of one sample: the top-left pixel and 8-bit fractional weights.
  struct Source {
    std::int32_t pixel = -1;  // y * width + x of the top-left neighbour, -1 outside
    std::uint16_t wx = 0;     // 0..256
    std::uint16_t wy = 0;
  };
  // Laid out profile by profile, row by row, the group's columns side by side.
  const Source* sources(int profile, int row_index) const {
    return sources_.data() + (static_cast<std::size_t>(profile) * static_cast<std::size_t>(rowCount()) +
                              static_cast<std::size_t>(row_index)) * static_cast<std::size_t>(group_size_);
  }

  cv::Size size_;
  int group_size_ = 1;
  int row_begin_ = 0;
  int row_end_ = 0;
  std::vector<Source> sources_;
  std::vector<std::pair<int, int>> inside_;
};

}  // namespace tankside::core
