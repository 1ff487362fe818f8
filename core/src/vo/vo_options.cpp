#include "tankside/core/vo/vo_options.h"

#include <Eigen/LU>
#include <stdexcept>
#include <string>

namespace tankside::core {

namespace {

void requireRange(double value, double low, double high, const char* name) {
  if (!(value >= low && value <= high)) {
    throw std::invalid_argument(std::string("vo.") + name + " " + std::to_string(value) +
                                " is outside [" + std::to_string(low) + ", " +
                                std::to_string(high) + "]");
  }
}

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
  requireRange(scale_m_per_px, 1e-7, 1.0, "scale_m_per_px");
  requireRange(resample_factor, 1, 16, "resample_factor");
  requireRange(template_fraction, 0.1, 0.9, "template_fraction");
  requireRange(min_texture_dn, 0.0, 255.0, "min_texture_dn");
  requireRange(min_score, -1.0, 1.0, "min_score");
  requireRange(min_score_when_predicted, -1.0, 1.0, "min_score_when_predicted");
  requireRange(noise_score_margin, 0.0, 1.0, "noise_score_margin");
  requireRange(min_score_floor, -1.0, 1.0, "min_score_floor");
  requireRange(refine_continuations, 0, 20, "refine_continuations");
  requireRange(prediction_gate_px, 0.0, 1000.0, "prediction_gate_px");
  requireRange(max_peak_ratio, 0.0, 1.0, "max_peak_ratio");
  requireRange(lobe_radius_px, 1, 64, "lobe_radius_px");
  requireRange(max_candidates, 1, 16, "max_candidates");
  requireRange(candidate_fraction, 0.0, 1.0, "candidate_fraction");
  requireRange(refine_stride_px, 1, 16, "refine_stride_px");
  requireRange(max_refine_iterations, 1, 100, "max_refine_iterations");
  requireRange(min_shift_sigma_px, 0.0, 100.0, "min_shift_sigma_px");
  requireRange(min_rotation_sigma_rad, 0.0, 1.0, "min_rotation_sigma_rad");
  requireRange(max_reference_age, 1, 1000, "max_reference_age");
  const Eigen::Matrix2d m = axes.body_from_image;
  if (std::abs(std::abs(m.determinant()) - 1.0) > 1e-9) {
    throw std::invalid_argument("vo.camera_axes: the axes matrix is not a signed permutation");
  }
}

const char* voMethodName(VoMethod method) {
  return method == VoMethod::kPaper ? "paper" : "refined";
}

}  // namespace tankside::core
