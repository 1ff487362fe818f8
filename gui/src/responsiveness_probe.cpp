#include "responsiveness_probe.h"

#include <algorithm>

namespace tankside::gui {

namespace {
constexpr int kBeatMs = 10;
constexpr int kWindowMs = 500;
}  // namespace

ResponsivenessProbe::ResponsivenessProbe(QObject* parent) : QObject(parent) {
  beat_timer_.setTimerType(Qt::PreciseTimer);
  beat_timer_.setInterval(kBeatMs);
  connect(&beat_timer_, &QTimer::timeout, this, &ResponsivenessProbe::beat);
  reset();
  beat_timer_.start();
}

void ResponsivenessProbe::reset() {
  worst_stall_ms_ = worst_age_ms_ = recent_stall_ms_ = recent_age_ms_ = 0.0;
  window_stall_ms_ = window_age_ms_ = last_age_ms_ = 0.0;
  since_beat_.start();
  window_.start();
}

void ResponsivenessProbe::recordDrawnAge(double age_ms) {
  last_age_ms_ = age_ms;
  window_age_ms_ = std::max(window_age_ms_, age_ms);
  worst_age_ms_ = std::max(worst_age_ms_, age_ms);
}

void ResponsivenessProbe::beat() {
  const double stall = std::max(0.0, static_cast<double>(since_beat_.nsecsElapsed()) * 1e-6 - kBeatMs);
  since_beat_.start();
  window_stall_ms_ = std::max(window_stall_ms_, stall);
  worst_stall_ms_ = std::max(worst_stall_ms_, stall);
  if (window_.elapsed() >= kWindowMs) {
    recent_stall_ms_ = window_stall_ms_;
    recent_age_ms_ = window_age_ms_;
    window_stall_ms_ = window_age_ms_ = 0.0;
    window_.start();
    emit updated();
  }
}

}  // namespace tankside::gui
