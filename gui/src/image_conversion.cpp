#include "image_conversion.h"

#include <opencv2/core.hpp>

namespace tankside::gui {

QImage toQImage(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U) return {};
  const auto stride = static_cast<qsizetype>(image.step[0]);
  switch (image.channels()) {
    case 1:
      return QImage(image.data, image.cols, image.rows, stride, QImage::Format_Grayscale8).copy();
    case 3:
      return QImage(image.data, image.cols, image.rows, stride, QImage::Format_BGR888).copy();
    case 4:
      return QImage(image.data, image.cols, image.rows, stride, QImage::Format_ARGB32).copy();
    default:
      return {};
  }
}

}  // namespace tankside::gui
