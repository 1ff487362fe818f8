#pragma once
// Settings of the downward-camera visual odometry (seed paper section 4), built from the
// `vo.*` parameters by voOptionsFrom() (vo_parameters.h).
//
// Image axes: +u to the right, +v down, in full-resolution pixels of the input frame.
// Body frame: +x forward, +y left, metres.

#include <Eigen/Core>
#include <string>

namespace tankside::core {

enum class VoMethod {
  // Exactly as the seed paper writes it: template from the centre of the previous frame,
  // integer correlation peak at the resampled resolution, every frame used.
  kPaper,
  // Sub-pixel, full-resolution refinement of the paper's peak, a confidence from the
  // correlation surface, rejection of untextured and ambiguous frames, a template placed
  // where the previous motion predicts it will be seen, and a covariance per increment.
  kRefined,
};

// Camera-to-body axes (eq. 14): which signed image axis each body axis follows.
// body (dx, dy) = scale * body_from_image * (du, dv). The seed paper's (and the simulator's)
// mount is "x=+v,y=+u": the floor moving down the image means the vehicle moved forward.
struct CameraAxes {
  Eigen::Matrix2d body_from_image = (Eigen::Matrix2d() << 0.0, 1.0, 1.0, 0.0).finished();

  // "x=+v,y=+u", "x=-u,y=+v", ...: each body axis from one signed image axis, the two image
  // axes different. Throws std::invalid_argument naming the text.
  static CameraAxes parse(const std::string& text);
  static const char* const kChoices[8];
};

struct VoOptions {
  VoMethod method = VoMethod::kRefined;
  double scale_m_per_px = 0.001;  // c of eq. 14; the simulator's downward camera default
  CameraAxes axes{};
  int resample_factor = 4;         // full-resolution pixels per resampled pixel
  double template_fraction = 0.5;  // template size as a share of the resampled frame
  // Refined method only.
  double min_texture_dn = 0.5;  // least RMS / 49 of the resampled filtered template, DN
  double min_score = 0.88;      // least normalised cross-correlation after alignment
  // ... unless the two frames' own measured noise explains a lower one: a right alignment of
  // frames with noise variances N1, N2 (after the preparation's filters) and filtered
  // variances V1, V2 correlates by about sqrt((1 - N1/V1)(1 - N2/V2)); the least correlation
  // accepted is that less noise_score_margin, between min_score_floor and min_score. 0 margin
  // and a floor at min_score: the fixed threshold.
  double noise_score_margin = 0.1;
  double min_score_floor = 0.3;
  // ... or a correlation at least this many robust sigmas of the resampled correlation surface
  // away from its peak (what the template reaches on floor it does not match) when that is
  // lower (0: off). The shift must then still be determined well in every direction:
  double significance_sigmas = 12.0;
  double min_noise_share = 0.7;      // ... and at least this share of what the noise allows
  double max_shift_sigma_px = 0.25;  // the alignment's translation sigma in its worst direction
  double max_sigma_ratio = 8.0;      // ... against its best direction
  double min_score_when_predicted = 0.6;  // ... for a shift within the gate of the prediction
  double prediction_gate_px = 3.0;        // how far a shift may be from the predicted one
  double max_peak_ratio = 0.8;            // greatest second-peak / peak outside the main lobe
  int lobe_radius_px = 2;                 // resampled pixels around the peak that belong to it
  int max_candidates = 3;                 // resampled peaks aligned at full resolution, at most
  double candidate_fraction = 0.6;        // ... those at least this share of the highest
  int refine_stride_px = 3;               // full-resolution template pixels used: every n-th
  int max_refine_iterations = 12;
  // An alignment still moving after max_refine_iterations (large motion with a turn, where the
  // first steps go slowly) goes on from where it stopped, at most this many more times.
  int refine_continuations = 2;
  // The turn the alignment's start looks for (sub_template_start.h); 0: starts at no turn.
  double max_rotation_deg = 6.0;
  // An alignment whose last step moved no template pixel farther than this share of its own
  // one-sigma uncertainty has settled (warp_refinement.h); 0: only the absolute step counts.
  double settled_fraction = 0.25;
  double min_shift_sigma_px = 0.03;  // floor of the reported shift sigma (model error)
  // Floor of the reported rotation sigma (model error). The alignment's own variance is
  // about half the true per-frame error, and the errors repeat in sign through a slow turn,
  // so on the simulator's floor the summed turns drift by about 0.016 rad a loop of
  // paper-room (~5000 frames): this floor makes the summed variance cover it
  // (tests/bench/vo_rotation_accuracy).
  double min_rotation_sigma_rad = 2e-4;
  bool predict_template = true;      // place the template where the last motion says
  int max_reference_age = 5;         // frames a reference is kept across failed matches
  // The vehicle's top speed over the floor (the seed paper's vehicle "moves at slow speeds")
  // and its greatest acceleration. The pipeline's stage (visual_odometry_stage.h) accepts only
  // a shift that this speed can reach in the time between the frames and, once the motion is
  // known, one that differs from the predicted shift by no more than this acceleration moves
  // it in that time: on a tiled floor the other periods of the pattern are then no rivals.
  // 0: no bound of that kind (both 0: every shift in the frame competes).
  double max_speed_mps = 0.5;
  double max_acceleration_mps2 = 1.0;

  // Throws std::invalid_argument naming the first bad value.
  void check() const;
  // Whether the frames' noise can move the threshold (else it is min_score, fixed).
  bool noiseSetsThreshold() const { return noise_score_margin > 0.0 || min_score_floor < min_score; }
};

const char* voMethodName(VoMethod method);

}  // namespace tankside::core
