#include "vo_overlay.h"

namespace tankside::gui {

VoOverlay voOverlayFrom(const core::VoFrameResult& result) {
  VoOverlay overlay;
  if (!result.has_reference) {
    overlay.caption = QStringLiteral("VO: first frame, kept as the reference");
    return overlay;
  }
  const core::ShiftEstimate& s = result.shift;
  const QRectF taken(s.template_left_px, s.template_top_px, s.template_width_px, s.template_height_px);
  overlay.rects.push_back({taken, QColor(200, 200, 210), true, QStringLiteral("template")});
  const QColor found = s.valid ? QColor(90, 255, 120) : QColor(255, 90, 80);
  overlay.rects.push_back({taken.translated(s.du_px, s.dv_px), found, false, QStringLiteral("match")});
  overlay.caption = QStringLiteral("VO score %1, shift (%2, %3) px")
                        .arg(s.score, 0, 'f', 3)
                        .arg(s.du_px, 0, 'f', 1)
                        .arg(s.dv_px, 0, 'f', 1);
  if (!s.valid) overlay.caption += QStringLiteral(", refused: ") + QString::fromStdString(s.reason);
  return overlay;
}

}  // namespace tankside::gui
