#pragma once
// Where the floor moved between two prepared downward frames (seed paper eqs. 12-13).
//
// The result follows formats.md (`tankside-cli vo`): a floor point seen at the centre
// (cx, cy) of the previous frame is seen at (cx + du, cy + dv) in the current one, in
// full-resolution pixels, +u right, +v down. A frame that cannot be trusted comes back with
// valid = false and a reason; its numbers are still filled in as far as they were measured.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "tankside/core/vo/prepared_frame.h"
#include "tankside/core/vo/vo_options.h"

namespace tankside::core {

struct ShiftEstimate {
  double du_px = 0.0;
  double dv_px = 0.0;
  double dtheta_rad = 0.0;  // image rotation (+u towards +v); refined method only
  // Variance of dtheta_rad (refined method only; 0 where the method measures no rotation).
  double dtheta_variance_rad2 = 0.0;
  // Normalised cross-correlation at the peak (eq. 12): of the resampled frames (paper), of
  // the aligned full-resolution frames (refined).
  double score = 0.0;
  double peak_ratio = 0.0;  // second peak / peak outside the main lobe; near 1: ambiguous
  double sharpness = 0.0;   // peak minus its neighbours' mean, resampled pixels
  double texture_dn = 0.0;  // RMS of the resampled template / 49: how much there was to track
  // Where the template was taken in the previous frame, in full-resolution pixels (top-left
  // corner and size); the match puts it at (left + du, top + dv) in the current frame.
  double template_left_px = 0.0;
  double template_top_px = 0.0;
  double template_width_px = 0.0;
  double template_height_px = 0.0;
  bool valid = false;
  std::string reason;                                        // why not valid; empty when valid
  Eigen::Matrix2d covariance_px2 = Eigen::Matrix2d::Zero();  // of (du, dv)
};

// A shift known beforehand within gate_px (from what the vehicle can physically do, or a
// motion measured otherwise): only correlation peaks and solutions within the gate are
// considered, rivals and ambiguity are judged among those alone, and alignment also starts
// from the prior itself. On a periodic floor (tiles, bricks) the other periods are then no
// rivals, and the period the prior names is tracked even where it is not among the highest
// resampled peaks. With a prediction as well, the prediction places the template and lowers
// the correlation needed (within prediction_gate_px); without, the prior does both.
struct ShiftPrior {
  Eigen::Vector2d shift_px = Eigen::Vector2d::Zero();
  double gate_px = 3.0;
};

// What the template search looked at (the station's frozen-pair view): the template taken
// from the previous resampled frame, the correlation surface of eq. 12 over the current one
// and its highest peak. Resampled pixels; full resolution is resample_factor times that.
struct ShiftDiagnostics {
  int resample_factor = 1;
  cv::Rect template_rect;  // in the previous resampled frame
  cv::Mat surface;         // CV_32F, normalised cross-correlation per template position
  cv::Point peak;          // the highest peak's template position in the current resampled frame
};

// `predicted_px`, when known, is the expected (du, dv) (from the previous motion): the
// refined method places its template so that it lands near the current frame's centre, and
// accepts a lower correlation (min_score_when_predicted) for a shift that agrees with it
// within prediction_gate_px. The frames must have the same size and have been prepared with
// the same options (std::invalid_argument otherwise).
ShiftEstimate estimateShift(const PreparedFrame& previous, const PreparedFrame& current,
                            const VoOptions& options,
                            const std::optional<Eigen::Vector2d>& predicted_px = std::nullopt,
                            const std::optional<ShiftPrior>& prior = std::nullopt,
                            ShiftDiagnostics* diagnostics = nullptr);

}  // namespace tankside::core
