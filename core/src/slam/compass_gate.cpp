#include "tankside/core/slam/compass_gate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tankside/core/model/angle.h"
#include "tankside/core/slam/data_association.h"

namespace tankside::core {

CompassGate::CompassGate(double window_s, double gate_probability, double shared_sigma_rad, double shared_time_s)
    : window_s_(window_s), shared_variance_rad2_(shared_sigma_rad * shared_sigma_rad), shared_time_s_(shared_time_s) {
  if (!(shared_time_s >= 0.0) || !std::isfinite(shared_time_s)) {
    throw std::invalid_argument("compass shared time " + std::to_string(shared_time_s) + " s must be >= 0");
  }
  if (!(shared_sigma_rad >= 0.0) || !std::isfinite(shared_sigma_rad)) {
    throw std::invalid_argument("compass shared sigma " + std::to_string(shared_sigma_rad) +
                                " rad must be >= 0");
  }
  if (!(window_s >= 0.0) || !std::isfinite(window_s)) {
    throw std::invalid_argument("compass window " + std::to_string(window_s) + " s must be >= 0");
  }
  if (!(gate_probability >= 0.5 && gate_probability < 1.0)) {
    throw std::invalid_argument("compass gate probability " + std::to_string(gate_probability) +
                                " must be in [0.5, 1)");
  }
  gate_nis_ = chiSquareQuantile(gate_probability, 1);
}

std::optional<HeadingFix> CompassGate::add(double t_s, double reading_rad, double sigma_rad,
                                           double estimate_rad, double estimate_variance_rad2) {
  if (!std::isfinite(reading_rad) || !(sigma_rad > 0.0) || !std::isfinite(estimate_rad) ||
      !(estimate_variance_rad2 >= 0.0)) {
    throw std::invalid_argument("compass reading " + std::to_string(reading_rad) + " / sigma " +
                                std::to_string(sigma_rad) + " or heading estimate is not usable");
  }
  if (!window_start_s_) window_start_s_ = t_s;
  innovation_sum_rad_ += wrapAngle(reading_rad - estimate_rad);
  variance_sum_rad2_ += sigma_rad * sigma_rad;
  ++readings_;
  if (t_s - *window_start_s_ < window_s_) return std::nullopt;

  const double n = static_cast<double>(readings_);
  const double mean_rad = innovation_sum_rad_ / n;
  // How far the mean may be off: the gate's test.
  const double mean_variance_rad2 = variance_sum_rad2_ / (n * n) + shared_variance_rad2_;
  // How much it tells the filter: the shared error counted once per shared_time_s. The
  // window's length runs from the end of the previous one (the readings between the two are
  // in this one); the first window, with nothing before it, counts once.
  double repeats = 1.0;
  if (shared_time_s_ > 0.0 && previous_window_end_s_) {
    repeats = std::max(1.0, shared_time_s_ / std::max(t_s - *previous_window_end_s_, 1e-3));
  }
  previous_window_end_s_ = t_s;
  const double told_variance_rad2 = variance_sum_rad2_ / (n * n) + shared_variance_rad2_ * repeats;
  HeadingFix fix{wrapAngle(estimate_rad + mean_rad), std::sqrt(told_variance_rad2), readings_};
  bool inside = mean_rad * mean_rad <= gate_nis_ * (estimate_variance_rad2 + mean_variance_rad2);
  if (inside) {
    refused_since_s_.reset();
  } else if (!refused_since_s_) {
    refused_since_s_ = *window_start_s_;
  }
  if (!inside && shared_time_s_ > 0.0 && t_s - *refused_since_s_ > shared_time_s_) {
    // Refused for longer than any disturbance holds: the filter, not the compass, is off.
    // Its pose variance is widened until the mean is at the gate's edge.
    const double needed_rad2 = mean_rad * mean_rad / gate_nis_ - mean_variance_rad2;
    fix.widen_pose_factor =
        estimate_variance_rad2 > 0.0 ? std::max(1.0, needed_rad2 / estimate_variance_rad2) : 1.0;
    inside = true;
    ++recoveries_;
    refused_since_s_.reset();
  }
  if (!inside) {
    refused_readings_ += readings_;
    ++refused_windows_;
  }
  window_start_s_.reset();
  innovation_sum_rad_ = 0.0;
  variance_sum_rad2_ = 0.0;
  readings_ = 0;
  if (!inside) return std::nullopt;
  return fix;
}

}  // namespace tankside::core
