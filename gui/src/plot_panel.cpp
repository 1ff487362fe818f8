#include "plot_panel.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTabWidget>
#include <QVBoxLayout>

#include "plot_view.h"

namespace tankside::gui {

namespace {

QString tabName(const core::Plot& plot) {
  if (plot.key == "position_error") return QObject::tr("Position error");
  if (plot.key == "heading_error") return QObject::tr("Heading error");
  if (plot.key == "nees") return QObject::tr("NEES");
  if (plot.key == "laser_range") return QObject::tr("Laser range");
  if (plot.key == "vo_score") return QObject::tr("VO score");
  return QString::fromStdString(plot.title);
}

}  // namespace

PlotPanel::PlotPanel(QWidget* parent) : QWidget(parent) {
  tabs_ = new QTabWidget(this);
  tabs_->setObjectName("plot_tabs");
  follow_ = new QCheckBox(tr("Follow cursor"), this);
  follow_->setChecked(true);
  auto* fit = new QPushButton(tr("Fit"), this);
  connect(follow_, &QCheckBox::toggled, this, [this](bool on) {
    for (auto& [key, view] : views_) view->setFollowCursor(on);
  });
  connect(fit, &QPushButton::clicked, this, [this] {
    if (PlotView* v = currentView()) v->fitAll();
  });
  auto* controls = new QHBoxLayout;
  controls->addWidget(follow_);
  controls->addWidget(fit);
  controls->addStretch(1);
  note_ = new QLabel(this);
  note_->setObjectName("plot_note");
  note_->setWordWrap(true);
  note_->setStyleSheet("background: #5a3a14; color: #ffe2b0; padding: 4px;");
  note_->hide();
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(controls);
  layout->addWidget(note_);
  layout->addWidget(tabs_, 1);
}

void PlotPanel::setPlots(const std::vector<core::Plot>& plots) {
  for (const core::Plot& plot : plots) {
    PlotView* target = view(plot.key);
    if (target == nullptr) {
      target = new PlotView(tabs_);
      target->setObjectName(QString::fromStdString("plot_" + plot.key));
      target->setFollowCursor(follow_->isChecked());
      tabs_->addTab(target, tabName(plot));
      views_.emplace_back(plot.key, target);
    }
    target->setPlot(plot);
  }
}

void PlotPanel::setCursorTime(double t_s) {
  for (auto& [key, view] : views_) view->setCursorTime(t_s);
}

void PlotPanel::setNote(const QString& text) {
  note_->setText(text);
  note_->setVisible(!text.isEmpty());
}

QString PlotPanel::note() const { return note_->text(); }

std::vector<core::Plot> PlotPanel::visiblePlots() const {
  std::vector<core::Plot> out;
  for (const auto& [key, view] : views_) {
    const auto [t0, t1] = view->visibleTimeRange();
    out.push_back(core::clipPlot(view->plot(), t0, t1));
  }
  return out;
}

PlotView* PlotPanel::view(const std::string& key) const {
  for (const auto& [k, v] : views_) {
    if (k == key) return v;
  }
  return nullptr;
}

bool PlotPanel::showPlot(const std::string& key) {
  PlotView* target = view(key);
  if (target == nullptr) return false;
  tabs_->setCurrentWidget(target);
  return true;
}

PlotView* PlotPanel::currentView() const { return qobject_cast<PlotView*>(tabs_->currentWidget()); }

}  // namespace tankside::gui
