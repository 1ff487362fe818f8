#include "camera_view.h"

#include <algorithm>
#include <cmath>

#include <QPainter>

namespace tankside::gui {

CameraView::CameraView(QString title, QWidget* parent) : QWidget(parent), title_(std::move(title)) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(160, 120);
  // Frames that stop coming must turn the picture STALE without any new frame to trigger it.
  repaint_.setInterval(250);
  connect(&repaint_, &QTimer::timeout, this, [this] {
    if (!image_.isNull()) update();
  });
  repaint_.start();
}

void CameraView::setExpectingFrames(bool expecting) {
  if (expecting == expecting_frames_) return;
  expecting_frames_ = expecting;
  if (expecting) received_.start();  // the limit counts from when frames are expected again
  update();
}

void CameraView::setFrame(const QImage& image, core::Stamp capture) {
  image_ = image;
  capture_ = capture;
  received_.start();
  update();
}

void CameraView::clearFrame(const QString& why) {
  image_ = QImage();
  placeholder_ = why;
  update();
}

void CameraView::setOverlay(std::vector<OverlayMark> marks, std::optional<core::Stamp> computed_from) {
  overlay_ = std::move(marks);
  overlay_stamp_ = computed_from;
  update();
}

void CameraView::setOverlayRects(std::vector<OverlayRect> rects, QString caption) {
  overlay_rects_ = std::move(rects);
  overlay_caption_ = std::move(caption);
  update();
}

QImage CameraView::renderImage(int width_px) const {
  const QSize source = image_.isNull() ? size() : image_.size();
  const int height_px = std::max(1, static_cast<int>(std::lround(static_cast<double>(width_px) * source.height() /
                                                                 std::max(1, source.width()))));
  QImage out(std::max(1, width_px), height_px, QImage::Format_RGB32);
  QPainter p(&out);
  draw(p, out.size());
  return out;
}

bool CameraView::isStale() const {
  if (image_.isNull() || !received_.isValid()) return true;
  return expecting_frames_ && received_.elapsed() > stale_after_ms_;
}

void CameraView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  draw(p, size());
}

void CameraView::draw(QPainter& p, const QSize& canvas) const {
  const QRect area(QPoint(0, 0), canvas);
  p.fillRect(area, QColor(18, 20, 24));
  p.setRenderHint(QPainter::SmoothPixmapTransform);
  if (image_.isNull()) {
    p.setPen(QColor(150, 155, 165));
    p.drawText(area.adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap,
               title_ + "\n" + (placeholder_.isEmpty() ? QStringLiteral("no signal") : placeholder_));
    return;
  }
  const QSize fitted = image_.size().scaled(canvas, Qt::KeepAspectRatio);
  const QRect target(QPoint((canvas.width() - fitted.width()) / 2, (canvas.height() - fitted.height()) / 2),
                     fitted);
  p.drawImage(target, image_);
  if (!overlay_.empty()) {
    const double sx = static_cast<double>(target.width()) / image_.width();
    const double sy = static_cast<double>(target.height()) / image_.height();
    p.setRenderHint(QPainter::Antialiasing);
    for (const OverlayMark& m : overlay_) {
      p.setPen(QPen(m.colour, 2));
      const double x = target.left() + (m.image_px.x() + 0.5) * sx;
      const double y = target.top() + (m.image_px.y() + 0.5) * sy;
      p.drawLine(QPointF(x - m.half_width_px * sx, y), QPointF(x + m.half_width_px * sx, y));
    }
  }
  if (!overlay_rects_.empty() || !overlay_caption_.isEmpty()) {
    const double sx = static_cast<double>(target.width()) / image_.width();
    const double sy = static_cast<double>(target.height()) / image_.height();
    p.setRenderHint(QPainter::Antialiasing);
    for (const OverlayRect& r : overlay_rects_) {
      p.setPen(QPen(r.colour, 2, r.dashed ? Qt::DashLine : Qt::SolidLine));
      p.setBrush(Qt::NoBrush);
      const QRectF drawn(target.left() + r.image_px.left() * sx, target.top() + r.image_px.top() * sy,
                         r.image_px.width() * sx, r.image_px.height() * sy);
      p.drawRect(drawn);
      if (!r.label.isEmpty()) p.drawText(drawn.topLeft() + QPointF(3, 13), r.label);
    }
    if (!overlay_caption_.isEmpty()) {
      p.setPen(QColor(240, 240, 160));
      p.drawText(target.adjusted(6, 4, -6, -4), Qt::AlignLeft | Qt::AlignBottom, overlay_caption_);
    }
  }
  const bool stale = isStale();
  QString caption = title_ + "  t=" + QString::fromStdString(capture_.toString()).left(12);
  if (overlay_stamp_) {
    caption += "  overlay t=" + QString::fromStdString(overlay_stamp_->toString()).left(12);
  }
  if (stale) caption += QStringLiteral("  STALE");
  p.setPen(stale ? QColor(255, 120, 90) : QColor(230, 235, 240));
  p.drawText(target.adjusted(6, 4, -6, -4), Qt::AlignLeft | Qt::AlignTop, caption);
  if (stale) {
    p.setPen(QPen(QColor(255, 120, 90), 3));
    p.drawRect(target.adjusted(1, 1, -2, -2));
  }
}

}  // namespace tankside::gui
