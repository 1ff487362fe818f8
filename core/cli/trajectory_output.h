#pragma once
// Trajectory output shared by the commands that estimate one (`slam`, `deadreckon`): the
// trajectory CSV of formats.md and the accuracy metrics in their JSON result.

#include <nlohmann/json.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/eval/trajectory_metrics.h"

namespace tankside::cli {

// A number, or null when it could not be computed.
nlohmann::json optionalJson(const std::optional<double>& value);

// Writes `t,x,y,theta`, one row per filter step, through a temporary file renamed into place;
// refuses a path that is one of `inputs`. Throws std::runtime_error naming the path.
void writeTrajectory(const std::string& path, const std::vector<core::TrajectoryRow>& rows,
                     const std::vector<std::filesystem::path>& inputs);


// Adds ate_rmse_m, rmse_unaligned_m, max_error_m, final_error_m and nees_mean.
void addTrajectoryMetrics(const core::TrajectoryMetrics& metrics, nlohmann::json& result);

}  // namespace tankside::cli
