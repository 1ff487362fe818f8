#include "tankside/core/vo/vo_parameters.h"

#include <string>
#include <vector>

namespace tankside::core {

namespace {

// Added for robustness on unseen floors (issue 16); kept apart from the ranges above.
void defineVoRobustnessParameters(ParameterRegistry& r, const VoOptions& d) {
  r.define(ParameterSpec::real("vo.noise_score_margin", d.noise_score_margin, "", 0.0, 1.0,
                               "refined: the correlation accepted is the one the two frames' measured noise "
                               "allows a right alignment, less this margin (between vo.min_score_floor and "
                               "vo.min_score)"));
  r.define(ParameterSpec::real("vo.min_score_floor", d.min_score_floor, "", -1.0, 1.0,
                               "refined: the least correlation accepted however noisy the frames"));
  r.define(ParameterSpec::integer("vo.refine_continuations", d.refine_continuations, "", 0, 20,
                                  "refined: an alignment still moving after vo.max_refine_iterations goes on "
                                  "this many more times"));
  r.define(ParameterSpec::real("vo.max_rotation_deg", d.max_rotation_deg, "deg", 0.0, 20.0,
                               "refined: the turn between frames the alignment's start looks for (from "
                               "sub-template peaks); 0 starts every alignment at no turn"));
  r.define(ParameterSpec::real("vo.settled_fraction", d.settled_fraction, "", 0.0, 1.0,
                               "refined: an alignment has settled when its last step is below this share of "
                               "its own one-sigma uncertainty (0: only the absolute step counts)"));
  r.define(ParameterSpec::real("vo.significance_sigmas", d.significance_sigmas, "", 0.0, 1000.0,
                               "refined: a correlation this many robust sigmas of the correlation surface away "
                               "from its peak is accepted even below what the noise explains (0: off)"));
  r.define(ParameterSpec::real("vo.max_shift_sigma_px", d.max_shift_sigma_px, "px", 0.0, 100.0,
                               "refined: greatest translation sigma of the alignment in its worst direction"));
  r.define(ParameterSpec::real("vo.max_sigma_ratio", d.max_sigma_ratio, "", 1.0, 1e6,
                               "refined: greatest ratio of the alignment's translation sigmas, worst to best "
                               "direction (more: texture running one way)"));
  r.define(ParameterSpec::real("vo.min_noise_share", d.min_noise_share, "", 0.0, 1.0,
                               "refined: a correlation accepted through vo.significance_sigmas is still at least "
                               "this share of what the frames' noise allows"));
}

}  // namespace

void defineVoParameters(ParameterRegistry& r) {
  const VoOptions d;
  defineVoRobustnessParameters(r, d);
  r.define(
      ParameterSpec::choice("vo.method", voMethodName(d.method), {"paper", "refined"},
                            "paper: centre template, integer peak at the resampled resolution; "
                            "refined: sub-pixel, checked, motion-predicted"));
  r.define(ParameterSpec::real("vo.scale_m_per_px", d.scale_m_per_px, "m/px", 1e-7, 1.0,
                               "floor distance per full-resolution pixel (c of eq. 14); "
                               "tankside-cli vo-scale measures it"));
  r.define(ParameterSpec::choice(
      "vo.camera_axes", "x=+v,y=+u",
      std::vector<std::string>(std::begin(CameraAxes::kChoices), std::end(CameraAxes::kChoices)),
      "which signed image axis each body axis follows (eq. 14); "
      "x=+v: the floor moving down the image is forward motion"));
  r.define(
      ParameterSpec::integer("vo.resample_factor", d.resample_factor, "", 1, 16,
                             "full-resolution pixels per resampled pixel of the template search"));
  r.define(ParameterSpec::real("vo.template_fraction", d.template_fraction, "", 0.1, 0.9,
                               "template width and height as a share of the frame's"));
  r.define(ParameterSpec::real(
      "vo.min_texture_dn", d.min_texture_dn, "DN", 0.0, 255.0,
      "refined: least contrast of the filtered template; less is too little texture"));
  r.define(ParameterSpec::real("vo.min_score", d.min_score, "", -1.0, 1.0,
                               "refined: least normalised cross-correlation at the peak"));
  r.define(ParameterSpec::real("vo.min_score_when_predicted", d.min_score_when_predicted, "", -1.0,
                               1.0,
                               "refined: least correlation for a shift that agrees with the "
                               "predicted motion (within vo.prediction_gate_px)"));
  r.define(ParameterSpec::real("vo.prediction_gate_px", d.prediction_gate_px, "px", 0.0, 1000.0,
                               "refined: greatest distance of a shift from the predicted one for "
                               "it to count as agreeing"));
  r.define(ParameterSpec::real("vo.max_peak_ratio", d.max_peak_ratio, "", 0.0, 1.0,
                               "refined: greatest second peak / peak; more is an ambiguous match"));
  r.define(ParameterSpec::integer("vo.lobe_radius_px", d.lobe_radius_px, "px", 1, 64,
                                  "refined: least half-width of the main peak, resampled pixels"));
  r.define(ParameterSpec::integer(
      "vo.max_candidates", d.max_candidates, "", 1, 16,
      "refined: competing correlation peaks aligned at full resolution, at most"));
  r.define(ParameterSpec::real(
      "vo.candidate_fraction", d.candidate_fraction, "", 0.0, 1.0,
      "refined: a competing peak is aligned when at least this share of the highest"));
  r.define(ParameterSpec::integer(
      "vo.refine_stride_px", d.refine_stride_px, "px", 1, 16,
      "refined: every n-th template pixel is used for the sub-pixel alignment"));
  r.define(ParameterSpec::integer("vo.max_refine_iterations", d.max_refine_iterations, "", 1, 100,
                                  "refined: most Gauss-Newton steps of the sub-pixel alignment"));
  r.define(ParameterSpec::real("vo.min_shift_sigma_px", d.min_shift_sigma_px, "px", 0.0, 100.0,
                               "refined: floor of each shift's reported sigma (model error)"));
  r.define(ParameterSpec::real("vo.min_rotation_sigma_rad", d.min_rotation_sigma_rad, "rad", 0.0, 1.0,
                               "refined: floor of each rotation's reported sigma (model error)"));
  r.define(
      ParameterSpec::flag("vo.predict_template", d.predict_template,
                          "refined: take the template where the last motion says it will be seen"));
  r.define(
      ParameterSpec::integer("vo.max_reference_age", d.max_reference_age, "frames", 1, 1000,
                             "refined: failed frames in a row matched against the last good one"));
  r.define(ParameterSpec::real("vo.max_speed_mps", d.max_speed_mps, "m/s", 0.0, 20.0,
                               "refined, in the pipeline: the vehicle's top speed over the floor; a "
                               "shift it cannot reach between two frames is no match (0: no bound)"));
  r.define(ParameterSpec::real("vo.max_acceleration_mps2", d.max_acceleration_mps2, "m/s^2", 0.0, 100.0,
                               "refined, in the pipeline: the vehicle's greatest acceleration; a shift "
                               "farther from the predicted one than it allows is no match (0: no bound)"));
}

const ParameterRegistry& voParameterCatalogue() { return parameterCatalogue<defineVoParameters>(); }

VoOptions voOptionsFrom(const ParameterRegistry& r) {
  VoOptions o;
  o.method = r.text("vo.method") == "paper" ? VoMethod::kPaper : VoMethod::kRefined;
  o.scale_m_per_px = r.real("vo.scale_m_per_px");
  o.axes = CameraAxes::parse(r.text("vo.camera_axes"));
  o.resample_factor = static_cast<int>(r.integer("vo.resample_factor"));
  o.template_fraction = r.real("vo.template_fraction");
  o.min_texture_dn = r.real("vo.min_texture_dn");
  o.min_score = r.real("vo.min_score");
  o.min_score_when_predicted = r.real("vo.min_score_when_predicted");
  o.prediction_gate_px = r.real("vo.prediction_gate_px");
  o.max_peak_ratio = r.real("vo.max_peak_ratio");
  o.lobe_radius_px = static_cast<int>(r.integer("vo.lobe_radius_px"));
  o.max_candidates = static_cast<int>(r.integer("vo.max_candidates"));
  o.candidate_fraction = r.real("vo.candidate_fraction");
  o.refine_stride_px = static_cast<int>(r.integer("vo.refine_stride_px"));
  o.max_refine_iterations = static_cast<int>(r.integer("vo.max_refine_iterations"));
  o.min_shift_sigma_px = r.real("vo.min_shift_sigma_px");
  o.min_rotation_sigma_rad = r.real("vo.min_rotation_sigma_rad");
  o.predict_template = r.flag("vo.predict_template");
  o.max_reference_age = static_cast<int>(r.integer("vo.max_reference_age"));
  o.max_speed_mps = r.real("vo.max_speed_mps");
  o.max_acceleration_mps2 = r.real("vo.max_acceleration_mps2");
  o.noise_score_margin = r.real("vo.noise_score_margin");
  o.min_score_floor = r.real("vo.min_score_floor");
  o.refine_continuations = static_cast<int>(r.integer("vo.refine_continuations"));
  o.max_rotation_deg = r.real("vo.max_rotation_deg");
  o.settled_fraction = r.real("vo.settled_fraction");
  o.significance_sigmas = r.real("vo.significance_sigmas");
  o.max_shift_sigma_px = r.real("vo.max_shift_sigma_px");
  o.max_sigma_ratio = r.real("vo.max_sigma_ratio");
  o.min_noise_share = r.real("vo.min_noise_share");
  o.check();
  return o;
}

}  // namespace tankside::core
