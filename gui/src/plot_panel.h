#pragma once
// The review plots side by side in tabs (position error, heading error, NEES, laser range,
// VO score), one PlotView each, all following one time cursor, with a note above them when
// some cannot be drawn (no ground truth). "Follow cursor" keeps the
// cursor in sight as it moves; "Fit" shows all the data of the current tab again.

#include <string>
#include <vector>

#include <QString>
#include <QWidget>

#include "tankside/core/review/review_series.h"

class QCheckBox;
class QLabel;
class QTabWidget;

namespace tankside::gui {

class PlotView;

class PlotPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PlotPanel(QWidget* parent = nullptr);

  // One tab per plot key, created at first sight and updated after.
  void setPlots(const std::vector<core::Plot>& plots);
  void setCursorTime(double t_s);
  // A line above the tabs (why some plots are empty); empty hides it.
  void setNote(const QString& text);
  QString note() const;

  // Each plot's data within the time range its view shows now (for the CSV export).
  std::vector<core::Plot> visiblePlots() const;

  PlotView* view(const std::string& key) const;  // null for an unknown key
  PlotView* currentView() const;
  // Brings the plot's tab to the front (its view renders only when on screen); false for an
  // unknown key.
  bool showPlot(const std::string& key);
  std::size_t plotCount() const { return views_.size(); }
  // Fixed, so that the dock keeps its size whatever the plots hold.
  QSize sizeHint() const override { return {560, 260}; }

 private:
  QTabWidget* tabs_ = nullptr;
  QCheckBox* follow_ = nullptr;
  QLabel* note_ = nullptr;
  std::vector<std::pair<std::string, PlotView*>> views_;
};

}  // namespace tankside::gui
