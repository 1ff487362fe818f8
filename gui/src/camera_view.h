#pragma once
// One camera's picture, scaled to fit with its aspect ratio kept, with the frame's stamp and
// age. With no frame (or a frame older than the stale limit) it says so instead of showing a
// frozen picture as if it were live.

#include <QElapsedTimer>
#include <QImage>
#include <QString>
#include <QWidget>

#include "tankside/core/model/stamp.h"

namespace tankside::gui {

class CameraView : public QWidget {
  Q_OBJECT

 public:
  explicit CameraView(QString title, QWidget* parent = nullptr);

  void setFrame(const QImage& image, core::Stamp capture);
  void clearFrame();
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
};

}  // namespace tankside::gui
