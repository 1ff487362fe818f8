#include "trajectory_output.h"

#include <sstream>
#include <stdexcept>

#include "tankside/core/model/output_file.h"

namespace tankside::cli {

nlohmann::json optionalJson(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

void writeTrajectory(const std::string& path, const std::vector<core::TrajectoryRow>& rows,
                     const std::vector<std::filesystem::path>& inputs) {
  std::ostringstream out;
  out.precision(10);
  out << "t,x,y,theta\n";
  for (const auto& r : rows) {
    out << r.t_s << "," << r.world_from_body.x() << "," << r.world_from_body.y() << ","
        << r.world_from_body.theta() << "\n";
  }
  core::writeOutputFile(path, out.str(), inputs, "trajectory");
}

void addTrajectoryMetrics(const core::TrajectoryMetrics& metrics, nlohmann::json& result) {
  result["ate_rmse_m"] = optionalJson(metrics.ate_rmse_m);
  result["rmse_unaligned_m"] = optionalJson(metrics.rmse_unaligned_m);
  result["max_error_m"] = optionalJson(metrics.max_error_m);
  result["final_error_m"] = optionalJson(metrics.final_error_m);
  result["nees_mean"] = optionalJson(metrics.nees_mean);
}

}  // namespace tankside::cli
