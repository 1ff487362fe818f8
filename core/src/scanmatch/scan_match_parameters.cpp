#include "tankside/core/scanmatch/scan_match_parameters.h"

namespace tankside::core {

namespace {

// Added for robustness on unseen logs (issue 16); kept apart from the ranges above.
void defineScanMatchCalibrationParameters(ParameterRegistry& r, const ScanMatcherOptions& d) {
  r.define(ParameterSpec::flag("scanmatch.calibrate_odometry", d.calibrate_odometry,
                               "a match's odometry prior has its covariance scaled by how far the recent "
                               "matches' scans alone were from the odometry (most likely scale, heading and "
                               "translation apart); off: the motion model's covariance as it is"));
  r.define(ParameterSpec::integer("scanmatch.calibration_window", d.calibration.window, "", 15, 100000,
                                  "the odometry's calibration is fitted to this many recent matches"));
  r.define(ParameterSpec::real("scanmatch.calibration_bias_t", d.calibration.bias_t, "", 0.1, 100.0,
                               "recent heading disagreements whose mean is this many standard errors from 0 "
                               "are a systematic error: the odometry's heading is then not trusted beyond its "
                               "model"));
  r.define(ParameterSpec::flag("scanmatch.calibrate_translation", d.calibration.translation,
                               "the calibration scales the odometry's translation covariance too; off: only "
                               "the heading's (a wheel odometry's translation error is mostly systematic)"));
  r.define(ParameterSpec::real("scanmatch.prior_conflict_mahalanobis2", d.prior_conflict_mahalanobis2, "", 0.0, 1e6,
                               "a match ending beyond this squared Mahalanobis distance of a calibrated (tighter) "
                               "prior is made again with the odometry model's covariance as the prior"));
}

}  // namespace

void defineScanMatchParameters(ParameterRegistry& r) {
  const ScanMatcherOptions d;
  r.define(ParameterSpec::integer("scanmatch.max_iterations", d.max_iterations, "", 1, 1000,
                                  "Gauss-Newton iterations of one match at most"));
  r.define(ParameterSpec::real("scanmatch.initial_pair_distance_m", d.initial_pair_distance_m, "m", 0.01, 10.0,
                               "a point pairs with the nearest previous point within this distance at first"));
  r.define(ParameterSpec::real("scanmatch.final_pair_distance_m", d.final_pair_distance_m, "m", 0.01, 10.0,
                               "... shrinking to this; farther points are other surfaces"));
  r.define(ParameterSpec::integer("scanmatch.shrink_iterations", d.shrink_iterations, "", 0, 1000,
                                  "iterations over which the pairing distance shrinks"));
  r.define(ParameterSpec::real("scanmatch.heading_search_rad", d.heading_search_rad, "rad", 0.0, 3.14159,
                               "coarse search of the heading this far either side of the odometry's "
                               "before the fine match; 0 turns it off"));
  r.define(ParameterSpec::real("scanmatch.heading_search_step_rad", d.heading_search_step_rad, "rad", 1e-4, 1.0,
                               "step of the coarse heading search"));
  r.define(ParameterSpec::integer("scanmatch.normal_neighbours", d.normal_neighbours, "", 1, 50,
                                  "beams either side whose points give a reference point its surface normal"));
  r.define(ParameterSpec::real("scanmatch.normal_max_distance_m", d.normal_max_distance_m, "m", 0.01, 10.0,
                               "neighbours farther than this from the point are another surface"));
  r.define(ParameterSpec::real("scanmatch.normal_max_residual_m", d.normal_max_residual_m, "m", 0.001, 1.0,
                               "a neighbourhood this far from straight (RMS) gives no normal: clutter"));
  r.define(ParameterSpec::real("scanmatch.point_sigma_m", d.point_sigma_m, "m", 1e-4, 1.0,
                               "residual of one point on its surface (range noise, texture)"));
  r.define(ParameterSpec::real("scanmatch.robust_scale_m", d.robust_scale_m, "m", 1e-4, 10.0,
                               "scale of the Cauchy kernel: residuals beyond it weigh less and less"));
  r.define(ParameterSpec::real("scanmatch.max_independent_points", d.max_independent_points, "", 1.0, 100000.0,
                               "the scans' information counts as at most this many independent points "
                               "(neighbouring residuals share the wall and the reference's noise)"));
  r.define(ParameterSpec::real("scanmatch.min_paired_fraction", d.min_paired_fraction, "", 0.0, 1.0,
                               "a match pairing fewer of the current scan's points is refused"));
  r.define(ParameterSpec::integer("scanmatch.min_pairs", d.min_pairs, "", 3, 100000,
                                  "a match pairing fewer points is refused"));
  r.define(ParameterSpec::real("scanmatch.max_odometry_mahalanobis2", d.max_odometry_mahalanobis2, "", 0.1,
                               1e6,
                               "a match farther from the odometry (squared Mahalanobis distance, 3 "
                               "degrees of freedom) is refused: it found the wrong walls"));
  r.define(ParameterSpec::flag("scanmatch.normal_uncertainty", d.normal_uncertainty,
                               "a pair's residual variance includes its reference normal's angular uncertainty "
                               "times the squared distance along the surface between the two points"));
  r.define(ParameterSpec::real("scanmatch.degenerate_information_ratio", d.degenerate_information_ratio, "", 0.0,
                               1e6,
                               "directions where the scans' information is below this multiple of the "
                               "odometry's are left to the odometry (mean and uncertainty); 0: never"));
  r.define(ParameterSpec::integer("scanmatch.map_key_scans", d.map.key_scans, "", 1, 100,
                                  "key scans in the local map a scan is matched against"));
  r.define(ParameterSpec::real("scanmatch.map_key_travel_m", d.map.key_travel_m, "m", 0.0, 100.0,
                               "a scan joins the local map after this much travel since the last key scan"));
  r.define(ParameterSpec::real("scanmatch.map_key_turn_rad", d.map.key_turn_rad, "rad", 0.0, 3.14159,
                               "... or this much turn"));
  r.define(ParameterSpec::integer("scanmatch.agreement_window", d.agreement.window, "", 0, 100000,
                                  "accepted matches whose summed disagreement with the odometry is judged "
                                  "against the odometry's model; 0: no guard"));
  r.define(ParameterSpec::real("scanmatch.agreement_max_mahalanobis2", d.agreement.max_mahalanobis2, "", 0.1, 1e6,
                               "beyond this summed disagreement (squared Mahalanobis distance, 3 degrees of "
                               "freedom) the scans are not followed: the odometry alone moves the estimate"));
  defineScanMatchCalibrationParameters(r, d);
}

const ParameterRegistry& scanMatchParameterCatalogue() {
  return parameterCatalogue<defineScanMatchParameters>();
}

ScanMatcherOptions scanMatcherOptionsFrom(const ParameterRegistry& r) {
  ScanMatcherOptions o;
  o.max_iterations = static_cast<int>(r.integer("scanmatch.max_iterations"));
  o.initial_pair_distance_m = r.real("scanmatch.initial_pair_distance_m");
  o.final_pair_distance_m = r.real("scanmatch.final_pair_distance_m");
  o.shrink_iterations = static_cast<int>(r.integer("scanmatch.shrink_iterations"));
  o.heading_search_rad = r.real("scanmatch.heading_search_rad");
  o.heading_search_step_rad = r.real("scanmatch.heading_search_step_rad");
  o.normal_neighbours = static_cast<int>(r.integer("scanmatch.normal_neighbours"));
  o.normal_max_distance_m = r.real("scanmatch.normal_max_distance_m");
  o.normal_max_residual_m = r.real("scanmatch.normal_max_residual_m");
  o.point_sigma_m = r.real("scanmatch.point_sigma_m");
  o.robust_scale_m = r.real("scanmatch.robust_scale_m");
  o.max_independent_points = r.real("scanmatch.max_independent_points");
  o.min_paired_fraction = r.real("scanmatch.min_paired_fraction");
  o.min_pairs = static_cast<int>(r.integer("scanmatch.min_pairs"));
  o.max_odometry_mahalanobis2 = r.real("scanmatch.max_odometry_mahalanobis2");
  o.normal_uncertainty = r.flag("scanmatch.normal_uncertainty");
  o.degenerate_information_ratio = r.real("scanmatch.degenerate_information_ratio");
  o.map.key_scans = static_cast<int>(r.integer("scanmatch.map_key_scans"));
  o.map.key_travel_m = r.real("scanmatch.map_key_travel_m");
  o.map.key_turn_rad = r.real("scanmatch.map_key_turn_rad");
  o.agreement.window = static_cast<int>(r.integer("scanmatch.agreement_window"));
  o.agreement.max_mahalanobis2 = r.real("scanmatch.agreement_max_mahalanobis2");
  o.calibrate_odometry = r.flag("scanmatch.calibrate_odometry");
  o.prior_conflict_mahalanobis2 = r.real("scanmatch.prior_conflict_mahalanobis2");
  o.calibration.window = static_cast<int>(r.integer("scanmatch.calibration_window"));
  o.calibration.translation = r.flag("scanmatch.calibrate_translation");
  o.calibration.bias_t = r.real("scanmatch.calibration_bias_t");
  o.check();
  return o;
}

}  // namespace tankside::core
