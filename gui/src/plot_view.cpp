#include "plot_view.h"

#include "vtk_image_capture.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <QTimer>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextMouseEvent.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include "tankside/core/review/svg_text.h"

namespace tankside::gui {

namespace {

// Legend entries a plot dock of the usual height (about 150 px of plot) shows whole.
constexpr std::size_t kLegendEntriesThatFit = 4;

// "#rrggbb" -> 0..255 components.
void parseColour(const std::string& hex, unsigned char rgb[3]) {
  for (int i = 0; i < 3; ++i) {
    rgb[i] = static_cast<unsigned char>(std::stoi(hex.substr(1 + 2 * i, 2), nullptr, 16));
  }
}

// The colour of a series: its track's own for error plots (a filter, a compared run, the run
// before a re-run: as on the map and in the report), a bound in its series' colour, the
// palette elsewhere.
std::string seriesColour(const core::TimeSeries& s, std::size_t index) {
  const std::string owner = s.bound ? s.label.substr(0, s.label.find(' ')) : s.label;
  if (const std::string known = core::trackColour(owner); known != "#555555") return known;
  if (s.label == "refused") return "#d00000";
  return core::paletteColour(index);
}

vtkSmartPointer<vtkTable> seriesTable(const std::vector<double>& t, const std::vector<double>& v,
                                      const std::string& label) {
  auto table = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> time;
  time->SetName("t_s");
  vtkNew<vtkDoubleArray> value;
  value->SetName(label.c_str());
  table->AddColumn(time);
  table->AddColumn(value);
  table->SetNumberOfRows(static_cast<vtkIdType>(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    table->SetValue(static_cast<vtkIdType>(i), 0, t[i]);
    table->SetValue(static_cast<vtkIdType>(i), 1, v[i]);
  }
  return table;
}

}  // namespace

class PlotView::Internals {
 public:
  QVTKOpenGLNativeWidget* widget = nullptr;
  QTimer* render_timer = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkContextView> view;
  vtkNew<vtkChartXY> chart;
  vtkSmartPointer<vtkTable> cursor_table;
  vtkPlot* cursor_plot = nullptr;
  core::Plot plot;
  std::size_t series_count = 0;
  std::vector<std::string> legend_labels;
  std::optional<double> cursor_t_s;
  bool follow = true;
  bool zoomed = false;  // the user (or setVisibleTimeRange) chose the x range
  bool stale = false;   // changed while not on screen
  double y_low = 0.0;
  double y_high = 1.0;

  void render() {
    if (!render_timer->isActive()) render_timer->start();
  }
  // A plot not on screen (a tab behind another, a hidden dock) is drawn when it shows.
  void renderNow(bool even_hidden = false) {
    render_timer->stop();
    if (!even_hidden && !widget->isVisible()) {
      stale = true;
      return;
    }
    stale = false;
    window->Render();
    widget->update();
  }

  vtkAxis* timeAxis() const { return chart->GetAxis(vtkAxis::BOTTOM); }

  void placeCursor() {
    const double t = cursor_t_s.value_or(std::numeric_limits<double>::quiet_NaN());
    cursor_table->SetValue(0, 0, t);
    cursor_table->SetValue(1, 0, t);
    cursor_table->SetValue(0, 1, y_low);
    cursor_table->SetValue(1, 1, y_high);
    cursor_table->Modified();
    cursor_plot->SetVisible(cursor_t_s.has_value());
    // Showing everything, the axis takes in the cursor line by itself; a range the user
    // zoomed to moves with the cursor.
    if (follow && zoomed && cursor_t_s) {
      vtkAxis* axis = timeAxis();
      const double lo = axis->GetMinimum();
      const double hi = axis->GetMaximum();
      const double width = hi - lo;
      if (width > 1e-6 && (t < lo || t > hi)) {
        // Keep the zoomed width; put the cursor three quarters across, so what comes next shows.
        axis->SetRange(t - 0.75 * width, t + 0.25 * width);
        axis->SetBehavior(vtkAxis::FIXED);
        zoomed = true;
      }
    }
  }
};

PlotView::PlotView(QWidget* parent) : QWidget(parent), internals_(std::make_unique<Internals>()) {
  Internals& in = *internals_;
  in.widget = new QVTKOpenGLNativeWidget(this);
  in.widget->setRenderWindow(in.window);
  in.view->SetRenderWindow(in.window);
  in.view->SetInteractor(in.window->GetInteractor());
  in.view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  in.view->GetScene()->AddItem(in.chart);
  in.chart->SetShowLegend(true);
  in.chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  in.chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  // Beside the plot, not over it: at a dock's usual height an inline legend hides the curves.
  in.chart->GetLegend()->SetInline(false);
  in.chart->GetLegend()->SetLabelSize(11);
  in.chart->SetZoomWithMouseWheel(true);
  in.chart->SetActionToButton(vtkChart::PAN, vtkContextMouseEvent::LEFT_BUTTON);
  in.chart->SetActionToButton(vtkChart::ZOOM, vtkContextMouseEvent::RIGHT_BUTTON);
  in.chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("time (s)");
  in.chart->GetTitleProperties()->SetFontSize(14);

  in.render_timer = new QTimer(this);
  in.render_timer->setSingleShot(true);
  in.render_timer->setInterval(0);
  connect(in.render_timer, &QTimer::timeout, this, [this] { internals_->renderNow(); });

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(in.widget);
  setMinimumSize(240, 120);
  setPlot(core::Plot{});
}

PlotView::~PlotView() = default;

void PlotView::setPlot(const core::Plot& plot) {
  Internals& in = *internals_;
  vtkAxis* axis = in.timeAxis();
  const double keep_lo = axis->GetMinimum();
  const double keep_hi = axis->GetMaximum();
  in.chart->ClearPlots();
  in.plot = plot;
  in.series_count = 0;
  in.chart->SetTitle(plot.empty_reason.empty() ? plot.title : plot.title + ": " + plot.empty_reason);
  in.chart->GetAxis(vtkAxis::LEFT)->SetTitle(plot.y_label);
  // A legend of 23 laser segments would hide the plot. Beyond four entries (several
  // estimates, each with its bound) a dock of the usual height cuts the legend off at the
  // bottom: the dashed bounds then leave it, and the title says what dashed means.
  in.chart->SetShowLegend(plot.series.size() <= 12);
  const bool bounds_in_legend = plot.series.size() <= kLegendEntriesThatFit;
  in.legend_labels.clear();
  bool hidden_bounds = false;
  in.y_low = std::numeric_limits<double>::infinity();
  in.y_high = -in.y_low;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const core::TimeSeries& s = plot.series[i];
    for (double v : s.value) {
      if (!std::isfinite(v)) continue;
      in.y_low = std::min(in.y_low, v);
      in.y_high = std::max(in.y_high, v);
    }
    const bool points = s.label == "refused";
    vtkPlot* line = in.chart->AddPlot(points ? vtkChart::POINTS : vtkChart::LINE);
    line->SetInputData(seriesTable(s.t_s, s.value, s.label), 0, 1);
    line->SetLabel(s.label);
    unsigned char rgb[3];
    parseColour(seriesColour(s, i), rgb);
    line->SetColor(rgb[0], rgb[1], rgb[2], 255);
    line->SetWidth(s.bound ? 1.0f : 2.0f);
    if (s.bound) line->GetPen()->SetLineType(vtkPen::DASH_LINE);
    // Only an estimate's own bounds ("ekf 2-sigma") leave; a band shared by all stays.
    const bool own_bound = s.bound && s.label.find("sigma") != std::string::npos;
    const bool in_legend = plot.series.size() <= 12 && (bounds_in_legend || !own_bound);
    line->SetLegendVisibility(in_legend);
    if (in_legend) in.legend_labels.push_back(s.label);
    hidden_bounds |= own_bound && !in_legend && plot.series.size() <= 12;
    ++in.series_count;
  }
  if (hidden_bounds) {
    in.chart->SetTitle(in.chart->GetTitle() + std::string(" (dashed: 2-sigma bounds)"));
  }
  if (!(in.y_high >= in.y_low)) {
    in.y_low = 0.0;
    in.y_high = 1.0;
  }
  in.cursor_table = seriesTable({0.0, 0.0}, {in.y_low, in.y_high}, "cursor");
  in.cursor_plot = in.chart->AddPlot(vtkChart::LINE);
  in.cursor_plot->SetInputData(in.cursor_table, 0, 1);
  in.cursor_plot->SetLabel("cursor");
  in.cursor_plot->SetLegendVisibility(false);
  in.cursor_plot->SetColor(220, 0, 0, 255);
  in.cursor_plot->SetWidth(1.5f);
  in.chart->RecalculateBounds();
  if (in.zoomed && keep_hi > keep_lo) {
    axis->SetRange(keep_lo, keep_hi);
    axis->SetBehavior(vtkAxis::FIXED);
  } else if (const auto span = core::plotTimeSpan(plot); span && span->second - span->first < 1e-6) {
    // One instant of data: a second either side of it, rather than a range of zero width.
    axis->SetRange(span->first - 1.0, span->first + 1.0);
    axis->SetBehavior(vtkAxis::FIXED);
  } else {
    axis->SetBehavior(vtkAxis::AUTO);
  }
  in.chart->Update();
  in.placeCursor();
  in.render();
}

const core::Plot& PlotView::plot() const { return internals_->plot; }
std::size_t PlotView::drawnSeries() const { return internals_->series_count; }
const std::vector<std::string>& PlotView::legendLabels() const { return internals_->legend_labels; }
std::string PlotView::title() const { return internals_->chart->GetTitle(); }

void PlotView::setCursorTime(double t_s) {
  internals_->cursor_t_s = t_s;
  internals_->placeCursor();
  internals_->render();
}

std::optional<double> PlotView::cursorTime() const { return internals_->cursor_t_s; }

void PlotView::setFollowCursor(bool follow) {
  internals_->follow = follow;
  internals_->placeCursor();
  internals_->render();
}

bool PlotView::followsCursor() const { return internals_->follow; }

std::pair<double, double> PlotView::visibleTimeRange() const {
  const Internals& in = *internals_;
  // Showing everything (the axis follows the data, and a tab not on screen has not drawn its
  // latest data yet): the data's own span.
  if (!in.zoomed) {
    auto span = core::plotTimeSpan(in.plot);
    if (in.cursor_t_s) {
      // The cursor line is one of the chart's plots, so the automatic range takes it in.
      if (!span) span = std::pair(*in.cursor_t_s, *in.cursor_t_s);
      span->first = std::min(span->first, *in.cursor_t_s);
      span->second = std::max(span->second, *in.cursor_t_s);
    }
    if (span) return *span;
  }
  vtkAxis* axis = in.timeAxis();
  return {axis->GetMinimum(), axis->GetMaximum()};
}

void PlotView::setVisibleTimeRange(double t0_s, double t1_s) {
  vtkAxis* axis = internals_->timeAxis();
  axis->SetRange(t0_s, t1_s);
  axis->SetBehavior(vtkAxis::FIXED);
  internals_->zoomed = true;
  internals_->placeCursor();
  internals_->render();
}

void PlotView::fitAll() {
  Internals& in = *internals_;
  in.zoomed = false;
  for (int a = 0; a < 4; ++a) in.chart->GetAxis(a)->SetBehavior(vtkAxis::AUTO);
  in.chart->RecalculateBounds();
  in.render();
}

void PlotView::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  if (internals_->stale) internals_->render();
}

QImage PlotView::renderImage(int width_px) {
  Internals& in = *internals_;
  in.renderNow(true);
  QImage image = captureRenderer(in.view->GetRenderer(), width_px);
  in.render();  // the window shows its normal view again
  return image;
}

}  // namespace tankside::gui
