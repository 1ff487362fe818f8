#pragma once
// How responsive the station is, measured where the user feels it: the longest stall of the
// GUI thread (a 10 ms timer that fired late) and the age of the state the views drew (from
// the worker's publication to the drawing), each as the worst over the recent window and
// over the whole run.

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

namespace tankside::gui {

class ResponsivenessProbe : public QObject {
  Q_OBJECT

 public:
  explicit ResponsivenessProbe(QObject* parent = nullptr);

  // The drawn state's age, in ms; only while the views follow the newest state.
  void recordDrawnAge(double age_ms);
  void reset();

  double worstStallMs() const { return worst_stall_ms_; }
  double worstDrawnAgeMs() const { return worst_age_ms_; }
  double recentStallMs() const { return recent_stall_ms_; }
  double recentDrawnAgeMs() const { return recent_age_ms_; }
  double lastDrawnAgeMs() const { return last_age_ms_; }

 signals:
  void updated();  // about twice a second

 private:
  void beat();

  QTimer beat_timer_;
  QElapsedTimer since_beat_;
  QElapsedTimer window_;
  double worst_stall_ms_ = 0.0;
  double worst_age_ms_ = 0.0;
  double recent_stall_ms_ = 0.0;
  double recent_age_ms_ = 0.0;
  double window_stall_ms_ = 0.0;
  double window_age_ms_ = 0.0;
  double last_age_ms_ = 0.0;
};

}  // namespace tankside::gui
