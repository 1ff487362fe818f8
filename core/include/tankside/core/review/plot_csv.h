#pragma once
// The plots' data as CSV, for the time range a reviewer is looking at. One sample per line in
// long form, so that series with different time bases share one file:
//
//   plot,series,t_s,value
//   position_error,ekf,12.5,0.0831
//
// Numbers with 17 significant digits (they read back to the same double).

#include <ostream>
#include <string>
#include <vector>

#include "tankside/core/review/review_series.h"

namespace tankside::core {

// Writes every sample of `plots` with t_s in [t0_s, t1_s].
void writePlotCsv(std::ostream& out, const std::vector<Plot>& plots, double t0_s, double t1_s);

// The same into a file; throws std::runtime_error naming the path when it cannot be written.
void writePlotCsvFile(const std::string& path, const std::vector<Plot>& plots, double t0_s, double t1_s);

}  // namespace tankside::core
