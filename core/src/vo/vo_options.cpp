#include "tankside/core/vo/vo_options.h"

#include <Eigen/LU>
#include <stdexcept>
#include <string>

#include "tankside/core/vo/vo_parameters.h"

namespace tankside::core {

namespace {

// "+v" -> (0, 1), "-u" -> (-1, 0).
bool parseImageAxis(const std::string& text, Eigen::RowVector2d& row) {
  if (text.size() != 2 || (text[0] != '+' && text[0] != '-')) return false;
  const double sign = text[0] == '+' ? 1.0 : -1.0;
  if (text[1] == 'u') {
    row << sign, 0.0;
  } else if (text[1] == 'v') {
    row << 0.0, sign;
  } else {
    return false;
  }
  return true;
}

}  // namespace

const char* const CameraAxes::kChoices[8] = {"x=+v,y=+u", "x=+v,y=-u", "x=-v,y=+u", "x=-v,y=-u",
                                             "x=+u,y=+v", "x=+u,y=-v", "x=-u,y=+v", "x=-u,y=-v"};

CameraAxes CameraAxes::parse(const std::string& text) {
  CameraAxes axes;
  Eigen::RowVector2d x_row;
  Eigen::RowVector2d y_row;
  const bool shaped =
      text.size() == 9 && text.compare(0, 2, "x=") == 0 && text.compare(4, 3, ",y=") == 0;
  if (!shaped || !parseImageAxis(text.substr(2, 2), x_row) ||
      !parseImageAxis(text.substr(7, 2), y_row) || x_row.cwiseAbs() == y_row.cwiseAbs()) {
    throw std::invalid_argument(
        "vo.camera_axes '" + text +
        "' is not of the form x=+v,y=+u (each body axis from a different signed image axis)");
  }
  axes.body_from_image << x_row, y_row;
  return axes;
}

void VoOptions::check() const {
  // Each value alone against its `vo.*` spec (vo_parameters.cpp), then the combination.
  const ParameterRegistry& specs = voParameterCatalogue();
  requireParameterValue(specs, "vo.scale_m_per_px", scale_m_per_px);
  requireParameterValue(specs, "vo.resample_factor", resample_factor);
  requireParameterValue(specs, "vo.template_fraction", template_fraction);
  requireParameterValue(specs, "vo.min_texture_dn", min_texture_dn);
  requireParameterValue(specs, "vo.min_score", min_score);
  requireParameterValue(specs, "vo.min_score_when_predicted", min_score_when_predicted);
  requireParameterValue(specs, "vo.noise_score_margin", noise_score_margin);
  requireParameterValue(specs, "vo.min_score_floor", min_score_floor);
  requireParameterValue(specs, "vo.refine_continuations", refine_continuations);
  requireParameterValue(specs, "vo.max_rotation_deg", max_rotation_deg);
  requireParameterValue(specs, "vo.settled_fraction", settled_fraction);
  requireParameterValue(specs, "vo.significance_sigmas", significance_sigmas);
  requireParameterValue(specs, "vo.max_shift_sigma_px", max_shift_sigma_px);
  requireParameterValue(specs, "vo.max_sigma_ratio", max_sigma_ratio);
  requireParameterValue(specs, "vo.min_noise_share", min_noise_share);
  requireParameterValue(specs, "vo.prediction_gate_px", prediction_gate_px);
  requireParameterValue(specs, "vo.max_peak_ratio", max_peak_ratio);
  requireParameterValue(specs, "vo.lobe_radius_px", lobe_radius_px);
  requireParameterValue(specs, "vo.max_candidates", max_candidates);
  requireParameterValue(specs, "vo.candidate_fraction", candidate_fraction);
  requireParameterValue(specs, "vo.refine_stride_px", refine_stride_px);
  requireParameterValue(specs, "vo.max_refine_iterations", max_refine_iterations);
  requireParameterValue(specs, "vo.min_shift_sigma_px", min_shift_sigma_px);
  requireParameterValue(specs, "vo.min_rotation_sigma_rad", min_rotation_sigma_rad);
  requireParameterValue(specs, "vo.max_reference_age", max_reference_age);
  requireParameterValue(specs, "vo.max_speed_mps", max_speed_mps);
  requireParameterValue(specs, "vo.max_acceleration_mps2", max_acceleration_mps2);
  const Eigen::Matrix2d m = axes.body_from_image;
  if (std::abs(std::abs(m.determinant()) - 1.0) > 1e-9) {
    throw std::invalid_argument("vo.camera_axes: the axes matrix is not a signed permutation");
  }
}

const char* voMethodName(VoMethod method) {
  return method == VoMethod::kPaper ? "paper" : "refined";
}

}  // namespace tankside::core
