#include "tankside/core/vo/vo_preview.h"

#include <stdexcept>

#include "tankside/core/vo/prepared_frame.h"

namespace tankside::core {

VoPreview::VoPreview(cv::Mat previous, cv::Mat current) : previous_(std::move(previous)), current_(std::move(current)) {}

VoPreviewResult VoPreview::run(const VoOptions& options) const {
  VoPreviewResult result;
  result.options = options;
  try {
    options.check();
    const PreparedFrame a = prepareFrame(previous_, options);
    const PreparedFrame b = prepareFrame(current_, options);
    result.shift = estimateShift(a, b, options, std::nullopt, std::nullopt, &result.diagnostics);
  } catch (const std::invalid_argument& e) {
    result = VoPreviewResult{};
    result.options = options;
    result.error = e.what();
  }
  return result;
}

}  // namespace tankside::core
