#pragma once
// One review plot (core::Plot) drawn by VTK's chart module: a vtkChartXY in a vtkContextView
// inside a QVTKOpenGLNativeWidget. Time on x. A red vertical line marks the time cursor;
// when the view follows the cursor, the x range moves to keep it in sight (keeping the
// width the user zoomed to). Zoom: the wheel, or a rectangle dragged with the right button;
// pan: the left button. VTK stays behind a pimpl.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <QImage>
#include <QWidget>

#include "tankside/core/review/review_series.h"

namespace tankside::gui {

class PlotView : public QWidget {
  Q_OBJECT

 public:
  explicit PlotView(QWidget* parent = nullptr);
  ~PlotView() override;

  // Replaces the data; the zoom is kept unless the view was showing everything.
  void setPlot(const core::Plot& plot);
  const core::Plot& plot() const;
  std::size_t drawnSeries() const;  // the data's series, without the cursor
  // The labels the legend shows, in order (none when the legend is off), and the title drawn.
  const std::vector<std::string>& legendLabels() const;
  std::string title() const;

  void setCursorTime(double t_s);
  std::optional<double> cursorTime() const;
  void setFollowCursor(bool follow);
  bool followsCursor() const;

  // The time range on the x axis now (after any zoom or pan).
  std::pair<double, double> visibleTimeRange() const;
  void setVisibleTimeRange(double t0_s, double t1_s);
  // Shows all the data again.
  void fitAll();

  // Renders now; `width_px` wide (the height keeps the view's aspect ratio).
  QImage renderImage(int width_px);

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  class Internals;
  std::unique_ptr<Internals> internals_;
};

}  // namespace tankside::gui
