#include "camera_view.h"

#include <algorithm>
#include <cmath>

#include <QPainter>

#include "text_layout.h"
#include "time_text.h"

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

void CameraView::setTimeOrigin(core::Stamp origin) {
  time_origin_ = origin;
  update();
}

QString CameraView::captionText() const {
  QString caption = title_ + "  t = " + timeText(capture_, time_origin_);
  if (overlay_stamp_) caption += "  overlay t = " + timeText(*overlay_stamp_, time_origin_);
  if (isStale()) caption += QStringLiteral("  STALE");
  return caption;
}

QRect CameraView::pictureRect(const QSize& canvas) const {
  const QSize fitted = image_.size().scaled(canvas, Qt::KeepAspectRatio);
  return {QPoint((canvas.width() - fitted.width()) / 2, (canvas.height() - fitted.height()) / 2), fitted};
}

std::vector<std::optional<QRectF>> CameraView::overlayLabelRects(const QSize& canvas) const {
  if (image_.isNull()) return std::vector<std::optional<QRectF>>(overlay_rects_.size());
  return labelRects(pictureRect(canvas.isEmpty() ? size() : canvas), QFontMetricsF(font()));
}

std::vector<std::optional<QRectF>> CameraView::labelRects(const QRect& target, const QFontMetricsF& metrics) const {
  const double sx = static_cast<double>(target.width()) / image_.width();
  const double sy = static_cast<double>(target.height()) / image_.height();
  // The caption's row at the top and the overlay caption's at the bottom stay clear.
  const double row = metrics.height() + 4.0;
  const QRectF bounds = QRectF(target).adjusted(2, row + 4, -2, -(row + 4));
  std::vector<LabelCandidates> labels;
  std::vector<std::size_t> owner;
  for (std::size_t i = 0; i < overlay_rects_.size(); ++i) {
    const OverlayRect& r = overlay_rects_[i];
    if (r.label.isEmpty()) continue;
    const QRectF box(target.left() + r.image_px.left() * sx, target.top() + r.image_px.top() * sy,
                     r.image_px.width() * sx, r.image_px.height() * sy);
    const QSizeF text(metrics.horizontalAdvance(r.label) + 6.0, metrics.height() + 2.0);
    // Inside the box's top-left corner first, then the other corners, then just outside.
    LabelCandidates c;
    c.places = {QRectF(box.topLeft() + QPointF(2, 2), text),
                QRectF(QPointF(box.left() + 2, box.bottom() - 2 - text.height()), text),
                QRectF(QPointF(box.right() - 2 - text.width(), box.top() + 2), text),
                QRectF(QPointF(box.right() - 2 - text.width(), box.bottom() - 2 - text.height()), text),
                QRectF(QPointF(box.left(), box.top() - 2 - text.height()), text),
                QRectF(QPointF(box.left(), box.bottom() + 2), text)};
    labels.push_back(std::move(c));
    owner.push_back(i);
  }
  const std::vector<std::optional<QRectF>> placed = placeLabels(labels, bounds);
  std::vector<std::optional<QRectF>> out(overlay_rects_.size());
  for (std::size_t k = 0; k < placed.size(); ++k) out[owner[k]] = placed[k];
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
  const QRect target = pictureRect(canvas);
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
    const std::vector<std::optional<QRectF>> label_at = labelRects(target, QFontMetricsF(p.font()));
    for (std::size_t i = 0; i < overlay_rects_.size(); ++i) {
      const OverlayRect& r = overlay_rects_[i];
      p.setPen(QPen(r.colour, 2, r.dashed ? Qt::DashLine : Qt::SolidLine));
      p.setBrush(Qt::NoBrush);
      const QRectF drawn(target.left() + r.image_px.left() * sx, target.top() + r.image_px.top() * sy,
                         r.image_px.width() * sx, r.image_px.height() * sy);
      p.drawRect(drawn);
    }
    // The labels over every box, on a dark backing so that a label crossing a box still reads.
    for (std::size_t i = 0; i < overlay_rects_.size(); ++i) {
      if (!label_at[i]) continue;
      p.fillRect(*label_at[i], QColor(0, 0, 0, 150));
      p.setPen(overlay_rects_[i].colour);
      p.drawText(*label_at[i], Qt::AlignCenter, overlay_rects_[i].label);
    }
    if (!overlay_caption_.isEmpty()) {
      p.setPen(QColor(240, 240, 160));
      p.drawText(target.adjusted(6, 4, -6, -4), Qt::AlignLeft | Qt::AlignBottom, overlay_caption_);
    }
  }
  const bool stale = isStale();
  p.setPen(stale ? QColor(255, 120, 90) : QColor(230, 235, 240));
  p.drawText(target.adjusted(6, 4, -6, -4), Qt::AlignLeft | Qt::AlignTop, captionText());
  if (stale) {
    p.setPen(QPen(QColor(255, 120, 90), 3));
    p.drawRect(target.adjusted(1, 1, -2, -2));
  }
}

}  // namespace tankside::gui
