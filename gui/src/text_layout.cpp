#include "text_layout.h"

#include <algorithm>

namespace tankside::gui {

std::vector<std::optional<QRectF>> placeLabels(const std::vector<LabelCandidates>& labels, const QRectF& bounds) {
  std::vector<std::optional<QRectF>> placed(labels.size());
  std::vector<QRectF> taken;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    for (const QRectF& place : labels[i].places) {
      if (!bounds.contains(place)) continue;
      // Touching edges are fine; sharing any area is not.
      const bool clear = std::none_of(taken.begin(), taken.end(), [&](const QRectF& other) {
        const QRectF common = other.intersected(place);
        return common.width() > 0.0 && common.height() > 0.0;
      });
      if (!clear) continue;
      placed[i] = place;
      taken.push_back(place);
      break;
    }
  }
  return placed;
}

QStringList wrapText(const QString& text, const QFontMetricsF& metrics, double width_px) {
  QStringList lines;
  QString line;
  const auto fits = [&](const QString& s) { return metrics.horizontalAdvance(s) <= width_px; };
  for (const QString& word : text.split(QLatin1Char(' '))) {
    const QString joined = line.isEmpty() ? word : line + QLatin1Char(' ') + word;
    if (fits(joined)) {
      line = joined;
      continue;
    }
    if (!line.isEmpty()) lines.push_back(line);
    line = word;
    // A word wider than the line on its own is cut where it must be, at least one character a line.
    while (!fits(line) && line.size() > 1) {
      int n = 1;
      while (n < line.size() && fits(line.left(n + 1))) ++n;
      lines.push_back(line.left(n));
      line = line.mid(n);
    }
  }
  if (!line.isEmpty() || lines.isEmpty()) lines.push_back(line);
  return lines;
}

}  // namespace tankside::gui
