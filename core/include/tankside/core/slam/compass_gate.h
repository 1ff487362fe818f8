#pragma once
// The compass as a heading measurement that the odometry can refuse.
//
// Each reading's innovation (reading minus the filter's heading at that instant) is collected
// over a window of window_s seconds; when the window closes, their mean is one measurement
// of the heading, with the variance of a mean of the readings' noise plus the variance of the
// error they share (shared_sigma_rad), and it is refused when it falls outside a chi-square
// gate (1 dof) of the filter's heading variance plus that variance. White compass noise
// averages out of the mean; a disturbance that holds over the window (steel near a wall)
// does not: it stands out against the heading the odometry and the landmarks keep, and where
// it is too small to stand out, the shared variance says how far the mean may still be off.
// With window_s = 0 every reading is its own window.
//
// The shared error also outlasts a window: a deviation that depends on the heading holds as
// long as the heading does, a wandering bias for its correlation time. Consecutive windows
// then repeat the same error, and taking each as new evidence would make the filter believe
// the compass far better than it is. With shared_time_s, a window shorter than that tells
// the filter the shared variance multiplied by shared_time_s / its length (the time since the
// previous window closed; the first window counts once): the windows within one correlation
// time together tell the shared error once, not once each. The gate itself still tests the
// mean against the shared error as it is, so a disturbance stands out as before.
//
// A refusal says the compass is disturbed, and a disturbance is an error the model lets hold
// for shared_time_s. When every window has been refused for longer than that (shared_time_s
// > 0), the model has no disturbance left to explain them, and the refusals say instead that
// the filter lost its heading and believes it too well: a turn the odometry missed, say, after
// which the gate would refuse the one sensor of absolute heading for ever. The window that
// closes such a run is then taken, after the filter's pose uncertainty is widened so far that
// its mean lies at the edge of the gate (HeadingFix::widen_pose_factor), as the consistency
// monitor widens an overconfident filter.
//
// Radians, wrapped to (-pi, pi].

#include <cstddef>
#include <optional>

namespace tankside::core {

struct HeadingFix {
  double heading_rad = 0.0;  // the filter's heading at the window's end plus the mean innovation
  double sigma_rad = 0.0;    // of the mean
  std::size_t readings = 0;
  // > 1 when the fix ends a run of refusals longer than the shared error holds: the filter's
  // pose covariance is to be multiplied by this before the fix is applied.
  double widen_pose_factor = 1.0;
};

class CompassGate {
 public:
  // shared_sigma_rad: the part of the compass error the readings of a window share (a
  // disturbance, a deviation left by the calibration), which their mean keeps. Throws
  // std::invalid_argument for window_s < 0, shared_sigma_rad < 0 or gate_probability outside
  // [0.5, 1).
  // shared_time_s: how long that shared error persists (0: within a window only).
  CompassGate(double window_s, double gate_probability, double shared_sigma_rad = 0.0, double shared_time_s = 0.0);

  // One reading at t_s with its noise, and the filter's heading and heading variance then.
  // Returns the measurement when this reading closes a window whose mean passes the gate;
  // nullopt while the window is open and when its mean is refused (refusedReadings() grows).
  std::optional<HeadingFix> add(double t_s, double reading_rad, double sigma_rad,
                                double estimate_rad, double estimate_variance_rad2);

  std::size_t refusedReadings() const { return refused_readings_; }
  std::size_t refusedWindows() const { return refused_windows_; }
  // Windows taken after a run of refusals longer than shared_time_s (see above).
  std::size_t recoveries() const { return recoveries_; }

 private:
  double window_s_;
  double gate_nis_;
  double shared_variance_rad2_;
  double shared_time_s_;
  std::optional<double> window_start_s_;
  std::optional<double> previous_window_end_s_;
  double innovation_sum_rad_ = 0.0;
  double variance_sum_rad2_ = 0.0;
  std::size_t readings_ = 0;
  std::size_t refused_readings_ = 0;
  std::size_t refused_windows_ = 0;
  std::optional<double> refused_since_s_;  // start of the first window of the current run of refusals
  std::size_t recoveries_ = 0;
};

}  // namespace tankside::core
