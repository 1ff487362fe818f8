#pragma once
// Motion that visual odometry may have missed. When its match fails for longer than it keeps
// a reference (vo.max_reference_age frames), the visual odometry starts again from a new frame
// and the motion in between is in no increment: a turn at 30 degrees per second through a
// quarter of a second of refused frames loses 7 degrees of heading, which a filter that takes
// the next increment as the whole motion since the last one never learns. The increments do
// not say what they cover, so an increment that arrives later than the camera's frame interval
// gets the uncertainty of the vehicle's recent motion over the extra time (one sigma: the
// distance and the turn it would have made at its recent rates), its mean unchanged: right
// when the match spanned the gap, within one sigma when the gap's motion was lost.

#include <array>
#include <cstddef>

#include <Eigen/Core>

namespace tankside::core {

class OdometryGap {
 public:
  // An increment of `delta_m` and `rotation_rad` (0 when the source measures no turn), `dt_s`
  // after the previous one: the covariance (x, y, theta in the increment's start axes) of the
  // motion it may have missed, zero when it came at the usual interval. It then counts towards
  // the recent interval and rates.
  Eigen::Matrix3d add(double dt_s, const Eigen::Vector2d& delta_m, double rotation_rad);

  // The usual interval between increments (the median of the recent ones), 0 before any.
  double interval() const;
  double speedMps() const { return speed_mps_; }
  double yawRateRadps() const { return yaw_rate_radps_; }

  // An increment this much later than the usual interval is late.
  static constexpr double kLateFactor = 1.5;

 private:
  static constexpr std::size_t kIntervals = 15;
  std::array<double, kIntervals> intervals_s_{};
  std::size_t count_ = 0;  // intervals recorded (the ring holds the last kIntervals)
  double speed_mps_ = 0.0;
  double yaw_rate_radps_ = 0.0;
};

}  // namespace tankside::core
