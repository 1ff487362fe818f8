#include "tankside/core/slam/odometry_gap.h"

#include <algorithm>
#include <cmath>

namespace tankside::core {

namespace {
// Smoothing of the recent rates per increment: about five increments' worth (a sixth of a
// second at 30 Hz), enough to average a noisy frame, short against a turn.
constexpr double kRateSmoothing = 0.2;
// Intervals needed before an increment can be judged late.
constexpr std::size_t kMinimumIntervals = 3;
}  // namespace

double OdometryGap::interval() const {
  const std::size_t n = std::min(count_, kIntervals);
  if (n == 0) return 0.0;
  std::array<double, kIntervals> sorted = intervals_s_;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2),
                   sorted.begin() + static_cast<std::ptrdiff_t>(n));
  return sorted[n / 2];
}

Eigen::Matrix3d OdometryGap::add(double dt_s, const Eigen::Vector2d& delta_m, double rotation_rad) {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !delta_m.allFinite() || !std::isfinite(rotation_rad)) {
    return covariance;
  }
  const double usual = interval();
  if (count_ >= kMinimumIntervals && dt_s > kLateFactor * usual) {
    const double gap_s = dt_s - usual;
    const double distance = speed_mps_ * gap_s;
    const double turn = yaw_rate_radps_ * gap_s;
    covariance.diagonal() << distance * distance, distance * distance, turn * turn;
    // A late increment's rates are not its motion over dt_s (part of it may be missing): the
    // recent rates and intervals stay as they were.
    return covariance;
  }
  intervals_s_[count_ % kIntervals] = dt_s;
  ++count_;
  const double speed = delta_m.norm() / dt_s;
  const double yaw_rate = std::abs(rotation_rad) / dt_s;
  if (count_ == 1) {
    speed_mps_ = speed;
    yaw_rate_radps_ = yaw_rate;
  } else {
    speed_mps_ += kRateSmoothing * (speed - speed_mps_);
    yaw_rate_radps_ += kRateSmoothing * (yaw_rate - yaw_rate_radps_);
  }
  return covariance;
}

}  // namespace tankside::core
