#pragma once
// Two downward images read from files and matched by the visual odometry: what `vo` and
// `vo-scale` share.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "tankside/core/vo/body_motion.h"
#include "tankside/core/vo/shift_estimator.h"
#include "tankside/core/vo/vo_options.h"

namespace tankside::cli {

struct FramePairMeasurement {
  core::ShiftEstimate shift;
  core::BodyMotion motion;
  double elapsed_ms = 0.0;  // preparing both frames and matching them, not reading the files
};

// Throws std::runtime_error naming the file when an image cannot be read or is not 8-bit,
// or when the two differ in size.
// `prior`: the shift known beforehand (--predict), see core::ShiftPrior.
FramePairMeasurement measureFramePair(const std::string& previous_path,
                                      const std::string& current_path,
                                      const core::VoOptions& options,
                                      const std::optional<core::ShiftPrior>& prior = std::nullopt);

// {"du_px","dv_px","dx_m","dy_m","score","valid","elapsed_ms", "reason" when not valid, ...}
nlohmann::json measurementJson(const FramePairMeasurement& measurement,
                               const core::VoOptions& options);

}  // namespace tankside::cli
