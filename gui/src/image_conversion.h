#pragma once
// OpenCV images to Qt images for display.

#include <QImage>
#include <opencv2/core/mat.hpp>

namespace tankside::gui {

// A deep copy of an 8-bit grey, BGR or BGRA image as a QImage; a null QImage for an empty
// matrix or any other pixel type (the caller shows "no signal").
QImage toQImage(const cv::Mat& image);

}  // namespace tankside::gui
