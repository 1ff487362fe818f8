#pragma once
// The visual odometry re-run on one frozen pair of downward frames, as the station's
// frozen-pair view does at every `vo.*` edit: both frames prepared with the options in force,
// the shift between them and what the template search looked at (shift_estimator.h:
// the template, the correlation surface, its peak).

#include <string>

#include <opencv2/core/mat.hpp>

#include "tankside/core/vo/shift_estimator.h"
#include "tankside/core/vo/vo_options.h"

namespace tankside::core {

struct VoPreviewResult {
  VoOptions options;
  ShiftEstimate shift;
  ShiftDiagnostics diagnostics;
  std::string error;  // why the frames or the options were refused; then nothing else is set
};

class VoPreview {
 public:
  // Two downward frames of the same size (8-bit grey or BGR), kept as given.
  VoPreview(cv::Mat previous, cv::Mat current);

  VoPreviewResult run(const VoOptions& options) const;

  const cv::Mat& previous() const { return previous_; }
  const cv::Mat& current() const { return current_; }

 private:
  cv::Mat previous_;
  cv::Mat current_;
};

}  // namespace tankside::core
