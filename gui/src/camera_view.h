#pragma once
// One camera's picture, scaled to fit with its aspect ratio kept, with the frame's stamp and
// the stamp of the overlay drawn on it (computed from that very picture). With no frame it
// says so; while frames are expected (live, or a replay playing) a picture older than the
// stale limit is marked STALE: a timer repaints the view, so the mark appears when frames
// stop, not only when the next one comes.

#include <optional>
#include <vector>

#include <QColor>
#include <QFontMetricsF>
#include <QElapsedTimer>
#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <QTimer>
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

// A rectangle over the picture, in the picture's own pixels (the visual odometry's template
// where it was taken and where it was found), with an optional label at its top-left corner.
struct OverlayRect {
  QRectF image_px;
  QColor colour;
  bool dashed = false;
  QString label;
};

class CameraView : public QWidget {
  Q_OBJECT

 public:
  explicit CameraView(QString title, QWidget* parent = nullptr);

  void setFrame(const QImage& image, core::Stamp capture);
  // No picture; `why` replaces "no signal" when given.
  void clearFrame(const QString& why = {});
  // Marks over the current picture, until replaced; an empty list removes them. `computed_from`
  // is the capture stamp of the picture they were computed from, shown beside the picture's.
  void setOverlay(std::vector<OverlayMark> marks, std::optional<core::Stamp> computed_from = std::nullopt);
  std::size_t overlayCount() const { return overlay_.size(); }
  const std::vector<OverlayMark>& overlay() const { return overlay_; }
  std::optional<core::Stamp> overlayStamp() const { return overlay_stamp_; }
  // Rectangles and a caption line (bottom left) over the current picture, until replaced.
  void setOverlayRects(std::vector<OverlayRect> rects, QString caption = {});
  const std::vector<OverlayRect>& overlayRects() const { return overlay_rects_; }
  const QString& overlayCaption() const { return overlay_caption_; }
  // The picture with its overlays as the view draws them, `width_px` wide (the height keeps
  // the picture's aspect ratio): the picture's own pixels resampled, not a screen grab.
  QImage renderImage(int width_px) const;
  bool hasFrame() const { return !image_.isNull(); }
  core::Stamp frameStamp() const { return capture_; }
  // The stamps in the caption count from `origin` (time_text.h).
  void setTimeOrigin(core::Stamp origin);
  // The caption line over the picture ("Forward camera  t = 12.345 s  overlay t = ...").
  QString captionText() const;
  // Where each overlay rectangle's label is drawn on a canvas of `canvas` size (the view's
  // own size by default), one entry per rectangle of overlayRects(): clear of each other and
  // inside the picture; nullopt for a rectangle without a label, or one with no room left.
  std::vector<std::optional<QRectF>> overlayLabelRects(const QSize& canvas = {}) const;
  // A frame is stale when none newer arrived within this many milliseconds while frames are
  // expected.
  void setStaleAfterMs(int ms) { stale_after_ms_ = ms; }
  void setExpectingFrames(bool expecting);
  bool isStale() const;

  QSize sizeHint() const override { return {320, 240}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  // Draws into `p` over a canvas of `canvas` size: the picture fitted, its overlays, caption.
  void draw(QPainter& p, const QSize& canvas) const;
  QRect pictureRect(const QSize& canvas) const;
  std::vector<std::optional<QRectF>> labelRects(const QRect& target, const QFontMetricsF& metrics) const;

  QString title_;
  QImage image_;
  core::Stamp capture_;
  core::Stamp time_origin_;
  QElapsedTimer received_;
  int stale_after_ms_ = 1000;
  bool expecting_frames_ = true;
  QString placeholder_;
  std::vector<OverlayMark> overlay_;
  std::optional<core::Stamp> overlay_stamp_;
  QTimer repaint_;
  std::vector<OverlayRect> overlay_rects_;
  QString overlay_caption_;
};

}  // namespace tankside::gui
