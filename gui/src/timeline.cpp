#include "timeline.h"

#include <algorithm>
#include <cmath>

#include <QComboBox>
#include <QFontMetrics>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

#include "time_text.h"

namespace tankside::gui {

namespace {

constexpr double kRates[] = {0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0};
constexpr int kMargin = 8;

}  // namespace

TimelineBar::TimelineBar(QWidget* parent) : QWidget(parent) {
  setMouseTracking(false);
  setCursor(Qt::PointingHandCursor);
}

double TimelineBar::xOf(core::Stamp t) const {
  if (!first || !last || *last <= *first) return kMargin;
  const double f = core::nanosecondsToSeconds(t - *first) / core::nanosecondsToSeconds(*last - *first);
  return kMargin + std::clamp(f, 0.0, 1.0) * (width() - 2 * kMargin);
}

core::Stamp TimelineBar::timeAt(double x) const {
  if (!first || !last || *last <= *first) return first.value_or(core::Stamp());
  const double f = std::clamp((x - kMargin) / std::max(1, width() - 2 * kMargin), 0.0, 1.0);
  return *first + static_cast<std::int64_t>(std::llround(f * static_cast<double>(*last - *first)));
}

void TimelineBar::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const int mid = height() / 2;
  const QRectF track(kMargin, mid - 4, width() - 2 * kMargin, 8);
  p.fillRect(rect(), QColor(28, 31, 38));
  p.fillRect(track, QColor(60, 66, 78));
  if (processed) {
    p.fillRect(QRectF(track.left(), track.top(), xOf(*processed) - track.left(), track.height()), QColor(70, 120, 170));
  }
  if (loop) {
    const double a = xOf(loop->first);
    const double b = xOf(loop->second);
    p.fillRect(QRectF(a, track.top() - 5, b - a, 3), QColor(240, 200, 80));
    p.fillRect(QRectF(a, track.bottom() + 2, b - a, 3), QColor(240, 200, 80));
  }
  p.setPen(QPen(QColor(120, 220, 255), 2));
  for (const TimelineBookmark& b : bookmarks) {
    const double x = xOf(b.time);
    const QPointF tri[3] = {{x, track.top() - 2}, {x - 5, 2.0}, {x + 5, 2.0}};
    p.setBrush(QColor(120, 220, 255));
    p.drawPolygon(tri, 3);
  }
  const double x = xOf(cursor);
  p.setPen(QPen(QColor(255, 255, 255), 2));
  p.drawLine(QPointF(x, 3), QPointF(x, height() - 3));
  p.setBrush(QColor(255, 255, 255));
  p.drawEllipse(QPointF(x, mid), 5, 5);
}

void TimelineBar::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || !first) return;
  dragging = true;
  cursor = timeAt(event->pos().x());
  update();
  emit scrubbed(cursor);
}

void TimelineBar::mouseMoveEvent(QMouseEvent* event) {
  if (!dragging) return;
  cursor = timeAt(event->pos().x());
  update();
  emit scrubbed(cursor);
}

void TimelineBar::mouseReleaseEvent(QMouseEvent* event) {
  if (!dragging || event->button() != Qt::LeftButton) return;
  dragging = false;
  cursor = timeAt(event->pos().x());
  update();
  emit released(cursor);
}

Timeline::Timeline(QWidget* parent) : QWidget(parent) {
  bar_ = new TimelineBar(this);
  bar_->setObjectName("timeline_bar");
  play_ = new QPushButton(tr("Play"), this);
  play_->setObjectName("timeline_play");
  play_->setShortcut(Qt::Key_Space);
  step_ = new QPushButton(tr("Step"), this);
  step_->setObjectName("timeline_step");
  step_->setToolTip(tr("Process up to the next forward frame (while paused)"));
  rate_ = new QComboBox(this);
  rate_->setObjectName("timeline_rate");
  for (double r : kRates) rate_->addItem(QString::number(r) + "x", r);
  rate_->setCurrentIndex(3);
  loop_in_ = new QPushButton(tr("Loop from"), this);
  loop_out_ = new QPushButton(tr("Loop to"), this);
  loop_clear_ = new QPushButton(tr("No loop"), this);
  live_ = new QPushButton(tr("Live"), this);
  time_ = new QLabel(this);
  time_->setMinimumWidth(150);
  status_ = new QLabel(this);
  status_->setStyleSheet("color: #e8b04a");

  // Transport and time on one row, the loop on the next: in one row the buttons made the
  // dock some 700 px wide at least, taking the plots' width at the bottom of the window.
  auto* buttons = new QHBoxLayout();
  buttons->setContentsMargins(0, 0, 0, 0);
  for (QWidget* w : std::initializer_list<QWidget*>{play_, step_, rate_, live_}) buttons->addWidget(w);
  buttons->addWidget(time_);
  buttons->addWidget(status_, 1);
  status_->setWordWrap(true);
  auto* loop_row = new QHBoxLayout();
  loop_row->setContentsMargins(0, 0, 0, 0);
  for (QWidget* w : std::initializer_list<QWidget*>{loop_in_, loop_out_, loop_clear_}) loop_row->addWidget(w);
  loop_row->addStretch(1);
  run_progress_ = new QProgressBar(this);
  run_progress_->setObjectName("timeline_run_progress");
  run_progress_->setRange(0, 1000);
  run_progress_->setTextVisible(true);
  run_cancel_ = new QPushButton(tr("Cancel"), this);
  run_cancel_->setObjectName("timeline_run_cancel");
  run_cancel_->setToolTip(tr("Stop the pipeline's run here; what was run stays in the history"));
  run_on_ = new QPushButton(tr("Run to end"), this);
  run_on_->setObjectName("timeline_run_on");
  run_on_->setToolTip(tr("Run the pipeline over the rest of the log, so that every seek is immediate"));
  rerun_ = new QPushButton(tr("Re-run"), this);
  rerun_->setObjectName("timeline_rerun");
  rerun_->setToolTip(tr("Run the pipeline over the whole log again with the parameters in force"));
  // The row keeps its height while the bar comes and goes, so the dock does not jump.
  for (QWidget* w : std::initializer_list<QWidget*>{run_progress_, run_cancel_}) {
    QSizePolicy policy = w->sizePolicy();
    policy.setRetainSizeWhenHidden(true);
    w->setSizePolicy(policy);
  }
  auto* run_row = new QHBoxLayout();
  run_row->setContentsMargins(0, 0, 0, 0);
  run_row->addWidget(run_progress_, 1);
  run_row->addWidget(run_cancel_);
  run_row->addStretch(0);
  run_row->addWidget(run_on_);
  run_row->addWidget(rerun_);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  layout->setSpacing(2);
  layout->addWidget(bar_);
  layout->addLayout(buttons);
  layout->addLayout(loop_row);
  layout->addLayout(run_row);
  connect(run_cancel_, &QPushButton::clicked, this, &Timeline::cancelRunRequested);
  connect(run_on_, &QPushButton::clicked, this, &Timeline::runToEndRequested);
  connect(rerun_, &QPushButton::clicked, this, &Timeline::rerunRequested);
  setRunProgress(std::nullopt, {});
  setRunControls(false, false);

  connect(play_, &QPushButton::clicked, this, &Timeline::playToggled);
  connect(step_, &QPushButton::clicked, this, &Timeline::stepRequested);
  connect(live_, &QPushButton::clicked, this, &Timeline::liveRequested);
  connect(rate_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int i) { emit rateChanged(rate_->itemData(i).toDouble()); });
  connect(bar_, &TimelineBar::scrubbed, this, [this](core::Stamp t) {
    showTime(t, false);
    emit scrubbed(t);
  });
  connect(bar_, &TimelineBar::released, this, [this](core::Stamp t) {
    showTime(t, false);
    emit seekRequested(t);
  });
  connect(loop_in_, &QPushButton::clicked, this, [this] {
    loop_in_time_ = bar_->cursor;
    if (bar_->loop) {
      setLoop(std::make_pair(*loop_in_time_, std::max(*loop_in_time_, bar_->loop->second)));
      emit loopChanged(bar_->loop);
    }
  });
  connect(loop_out_, &QPushButton::clicked, this, [this] {
    const core::Stamp from = loop_in_time_.value_or(bar_->first.value_or(core::Stamp()));
    setLoop(std::make_pair(std::min(from, bar_->cursor), std::max(from, bar_->cursor)));
    emit loopChanged(bar_->loop);
  });
  connect(loop_clear_, &QPushButton::clicked, this, [this] {
    loop_in_time_.reset();
    setLoop(std::nullopt);
    emit loopChanged(std::nullopt);
  });
  setLive(false);
}

void Timeline::setSpan(std::optional<core::Stamp> first, std::optional<core::Stamp> last) {
  bar_->first = first;
  bar_->last = last;
  bar_->update();
}

void Timeline::setProcessed(std::optional<core::Stamp> upto) {
  bar_->processed = upto;
  bar_->update();
}

void Timeline::setCursor(core::Stamp t) {
  if (bar_->dragging) return;
  bar_->cursor = t;
  showTime(t, true);
  bar_->update();
}

void Timeline::showTime(core::Stamp t, bool with_end) {
  time_->setText(timeText(t, origin_) + (with_end && bar_->last ? " / " + timeText(*bar_->last, origin_) : QString()));
}

void Timeline::setTimeOrigin(core::Stamp origin) {
  origin_ = origin;
  showTime(bar_->cursor, !bar_->dragging);
}

QString Timeline::timeLabelText() const { return time_->text(); }

void Timeline::setPlaying(bool playing) { play_->setText(playing ? tr("Pause") : tr("Play")); }

void Timeline::setLive(bool live) {
  rate_->setEnabled(!live);
  step_->setEnabled(!live);
  loop_in_->setEnabled(!live);
  loop_out_->setEnabled(!live);
  loop_clear_->setEnabled(!live);
  live_->setVisible(live);
}

void Timeline::setBookmarks(std::vector<TimelineBookmark> bookmarks) {
  bar_->bookmarks = std::move(bookmarks);
  bar_->update();
}

void Timeline::setLoop(std::optional<std::pair<core::Stamp, core::Stamp>> loop) {
  bar_->loop = loop;
  bar_->update();
}

void Timeline::setStatusText(const QString& text) { status_->setText(text); }

void Timeline::setRunProgress(std::optional<double> fraction, const QString& text) {
  run_progress_->setVisible(fraction.has_value());
  run_cancel_->setVisible(fraction.has_value());
  if (!fraction) return;
  run_progress_->setValue(static_cast<int>(std::lround(std::clamp(*fraction, 0.0, 1.0) * 1000.0)));
  run_text_ = text;
  run_progress_->setToolTip(text);
  fitRunText();
}

void Timeline::fitRunText() {
  // A text wider than the bar is cut at both ends by the style; cut it at its end instead,
  // keeping the percentage, and leave the whole text in the tooltip.
  const QString percent = QStringLiteral(" (%p%)");
  const QFontMetrics metrics(run_progress_->font());
  const int room = run_progress_->contentsRect().width() - metrics.horizontalAdvance(QStringLiteral(" (100%)")) - 16;
  run_progress_->setFormat(metrics.elidedText(run_text_, Qt::ElideRight, std::max(room, 0)) + percent);
}

QString Timeline::runProgressText() const { return run_progress_->text(); }

void Timeline::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  // The bar has its new width only once the layout has run.
  QMetaObject::invokeMethod(this, [this] { fitRunText(); }, Qt::QueuedConnection);
}

void Timeline::setRunControls(bool replay, bool can_run_on) {
  rerun_->setVisible(replay);
  run_on_->setVisible(replay && can_run_on);
}

bool Timeline::runProgressVisible() const { return !run_progress_->isHidden(); }
double Timeline::runProgressFraction() const { return run_progress_->value() / 1000.0; }

core::Stamp Timeline::cursor() const { return bar_->cursor; }
std::optional<core::Stamp> Timeline::spanFirst() const { return bar_->first; }
std::optional<core::Stamp> Timeline::spanLast() const { return bar_->last; }
const std::vector<TimelineBookmark>& Timeline::bookmarks() const { return bar_->bookmarks; }
std::optional<std::pair<core::Stamp, core::Stamp>> Timeline::loop() const { return bar_->loop; }
bool Timeline::isDragging() const { return bar_->dragging; }

}  // namespace tankside::gui
