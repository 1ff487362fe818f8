#pragma once
// Text laid out in the views so that all of it reads. Labels drawn over a picture: each
// offers its places in order of preference (in its box's corner, beside the box, in a lower
// row, ...) and takes the first one that is inside the bounds and clear of every label placed
// before it, so no two overlap and none leaves the picture; a label that fits nowhere is left
// out and the view offers its text another way (a tooltip, a list). Long text in a narrow
// place: broken into lines instead of cut off. Coordinates are the view's pixels.

#include <optional>
#include <vector>

#include <QFontMetricsF>
#include <QRectF>
#include <QString>
#include <QStringList>

namespace tankside::gui {

struct LabelCandidates {
  std::vector<QRectF> places;  // in order of preference, each the label's whole box
};

// One entry per label, in the order given: the place it took, or nullopt when none was free.
// Labels are placed in the order given, so the earlier ones win.
std::vector<std::optional<QRectF>> placeLabels(const std::vector<LabelCandidates>& labels, const QRectF& bounds);

// `text` broken into lines no wider than `width_px` in `metrics`: at spaces where it can be,
// inside a word only where the word alone is wider than the line. Nothing is dropped: joined
// with spaces where it was broken at one, the lines give back the text.
QStringList wrapText(const QString& text, const QFontMetricsF& metrics, double width_px);

}  // namespace tankside::gui
