#pragma once
// One camera's picture, scaled to fit with its aspect ratio kept, with the frame's stamp and
// age. With no frame (or a frame older than the stale limit) it says so instead of showing a
// frozen picture as if it were live.

#include <vector>

#include <QColor>
#include <QElapsedTimer>
#include <QImage>
#include <QPointF>
#include <QString>
#include <QWidget>

#include "tankside/core/model/stamp.h"

namespace tankside::gui {

// A short horizontal tick drawn over the picture, in the picture's own pixels (for the laser
// lines found in each image segment).
struct OverlayMark {
  QPointF image_px;
  double half_width_px = 6.0;
  QColor colour;
};

class CameraView : public QWidget {
  Q_OBJECT

 public:
  explicit CameraView(QString title, QWidget* parent = nullptr);

  void setFrame(const QImage& image, core::Stamp capture);
  void clearFrame();
  // Marks over the current picture, until replaced; an empty list removes them.
  void setOverlay(std::vector<OverlayMark> marks);
  std::size_t overlayCount() const { return overlay_.size(); }
  bool hasFrame() const { return !image_.isNull(); }
  // A frame is stale when none newer arrived within this many milliseconds.
  void setStaleAfterMs(int ms) { stale_after_ms_ = ms; }
  bool isStale() const;

  QSize sizeHint() const override { return {320, 240}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString title_;
  QImage image_;
  core::Stamp capture_;
  QElapsedTimer received_;
  int stale_after_ms_ = 1000;
  std::vector<OverlayMark> overlay_;
};

}  // namespace tankside::gui
