#pragma once
// The trajectory and map CSV of formats.md, section 2, written the same way by `slam`, the
// report and the station's export:
//  - trajectory: header `t,x,y,theta`, one row per filter step (s, m, m, rad);
//  - map: header `id,x,y,sxx,sxy,syy`, each landmark's mean (m) and 2x2 covariance (m^2).

#include <ostream>
#include <string>
#include <vector>

#include "tankside/core/eval/trajectory_metrics.h"
#include "tankside/core/model/snapshot.h"

namespace tankside::core {

void writeTrajectoryCsv(std::ostream& out, const std::vector<TrajectoryRow>& rows);
void writeMapCsv(std::ostream& out, const std::vector<LandmarkEstimate>& landmarks);

// Into files; throw std::runtime_error naming the path when it cannot be written.
void writeTrajectoryCsvFile(const std::string& path, const std::vector<TrajectoryRow>& rows);
void writeMapCsvFile(const std::string& path, const std::vector<LandmarkEstimate>& landmarks);

}  // namespace tankside::core
