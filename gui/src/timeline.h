#pragma once
// One timeline for replay and live: play/pause, step one frame, the rate (0.1x to 10x), a
// loop range, and a bar to seek on by dragging, with the stretch already processed, the
// loop and the bookmarks drawn on it; for a replay, the progress of the pipeline's run over
// the log with its Cancel button, and Run to end / Re-run. It only shows and asks: the
// station controller owns the time.

#include <optional>
#include <utility>
#include <vector>

#include <QString>
#include <QWidget>

#include "tankside/core/model/stamp.h"

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;

namespace tankside::gui {

class TimelineBar;

struct TimelineBookmark {
  core::Stamp time;
  QString label;
};

class Timeline : public QWidget {
  Q_OBJECT

 public:
  explicit Timeline(QWidget* parent = nullptr);

  // The whole span the cursor can take (a log's; live: what the history holds).
  void setSpan(std::optional<core::Stamp> first, std::optional<core::Stamp> last);
  // Up to where the pipeline has run (a log; live: the newest state).
  void setProcessed(std::optional<core::Stamp> upto);
  void setCursor(core::Stamp t);
  // The times written beside the bar count from `origin` (time_text.h).
  void setTimeOrigin(core::Stamp origin);
  QString timeLabelText() const;
  void setPlaying(bool playing);
  // Live sources: no rate, step or loop; "Live" returns the cursor to the newest state.
  void setLive(bool live);
  void setBookmarks(std::vector<TimelineBookmark> bookmarks);
  void setLoop(std::optional<std::pair<core::Stamp, core::Stamp>> loop);
  void setStatusText(const QString& text);
  // The run of the pipeline over the log: a fraction in [0, 1] shows the bar and Cancel,
  // nullopt hides them.
  void setRunProgress(std::optional<double> fraction, const QString& text);
  // Re-run shown (a replay); Run to end offered (a replay not yet run to its end, no run on).
  void setRunControls(bool replay, bool can_run_on);
  bool runProgressVisible() const;
  double runProgressFraction() const;

  core::Stamp cursor() const;
  std::optional<core::Stamp> spanFirst() const;
  std::optional<core::Stamp> spanLast() const;
  const std::vector<TimelineBookmark>& bookmarks() const;
  std::optional<std::pair<core::Stamp, core::Stamp>> loop() const;
  bool isDragging() const;
  TimelineBar* bar() const { return bar_; }
  // What the run's bar shows: its text cut to the bar's width, the percentage always kept.
  QString runProgressText() const;

 protected:
  void resizeEvent(QResizeEvent* event) override;

 signals:
  void playToggled();
  void stepRequested();
  void rateChanged(double rate);
  void scrubbed(core::Stamp t);        // while dragging: show the state there
  void seekRequested(core::Stamp t);   // on release: go there
  void loopChanged(std::optional<std::pair<core::Stamp, core::Stamp>> loop);
  void liveRequested();
  void runToEndRequested();
  void cancelRunRequested();
  void rerunRequested();

 private:
  TimelineBar* bar_ = nullptr;
  QPushButton* play_ = nullptr;
  QPushButton* step_ = nullptr;
  QPushButton* loop_in_ = nullptr;
  QPushButton* loop_out_ = nullptr;
  QPushButton* loop_clear_ = nullptr;
  QPushButton* live_ = nullptr;
  QComboBox* rate_ = nullptr;
  QLabel* time_ = nullptr;
  QLabel* status_ = nullptr;
  QProgressBar* run_progress_ = nullptr;
  QPushButton* run_cancel_ = nullptr;
  QPushButton* run_on_ = nullptr;
  QPushButton* rerun_ = nullptr;
  std::optional<core::Stamp> loop_in_time_;
  core::Stamp origin_;
  QString run_text_;
  void showTime(core::Stamp t, bool with_end);
  void fitRunText();
};

// The bar itself: click or drag to seek.
class TimelineBar : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineBar(QWidget* parent = nullptr);
  QSize sizeHint() const override { return {600, 34}; }
  QSize minimumSizeHint() const override { return {120, 28}; }

  std::optional<core::Stamp> first;
  std::optional<core::Stamp> last;
  std::optional<core::Stamp> processed;
  core::Stamp cursor;
  std::vector<TimelineBookmark> bookmarks;
  std::optional<std::pair<core::Stamp, core::Stamp>> loop;
  bool dragging = false;

  // The bar's x for `t`, and back.
  double xOf(core::Stamp t) const;
  core::Stamp timeAt(double x) const;

 signals:
  void scrubbed(core::Stamp t);
  void released(core::Stamp t);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
};

}  // namespace tankside::gui
