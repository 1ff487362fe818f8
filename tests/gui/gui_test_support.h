#pragma once
// Shared helpers of the GUI tests.

#include <chrono>
#include <functional>

#include <QColor>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QTemporaryDir>
#include <QTest>

namespace tankside::gui::testing {

// Processes events until `done` holds or the time runs out; returns done().
inline bool waitFor(const std::function<bool()>& done, int timeout_ms = 5000) {
  QElapsedTimer timer;
  timer.start();
  while (!done()) {
    if (timer.elapsed() > timeout_ms) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    QTest::qWait(10);
  }
  return true;
}

// Fraction of pixels farther than `tolerance` (per channel) from `background`.
inline double fractionUnlike(const QImage& image, QColor background, int tolerance = 12) {
  if (image.isNull()) return 0.0;
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  std::size_t unlike = 0;
  for (int y = 0; y < rgb.height(); ++y) {
    const auto* row = reinterpret_cast<const QRgb*>(rgb.constScanLine(y));
    for (int x = 0; x < rgb.width(); ++x) {
      if (std::abs(qRed(row[x]) - background.red()) > tolerance ||
          std::abs(qGreen(row[x]) - background.green()) > tolerance ||
          std::abs(qBlue(row[x]) - background.blue()) > tolerance) {
        ++unlike;
      }
    }
  }
  return static_cast<double>(unlike) / (static_cast<double>(rgb.width()) * rgb.height());
}

}  // namespace tankside::gui::testing
