#include "tankside/core/review/trajectory_csv.h"

#include <fstream>
#include <stdexcept>

namespace tankside::core {

namespace {

template <typename Write>
void writeFile(const std::string& path, Write write) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  write(out);
  if (!out) throw std::runtime_error("error writing " + path);
}

}  // namespace

void writeTrajectoryCsv(std::ostream& out, const std::vector<TrajectoryRow>& rows) {
  out.precision(10);
  out << "t,x,y,theta\n";
  for (const auto& r : rows) {
    out << r.t_s << "," << r.world_from_body.x() << "," << r.world_from_body.y() << ","
        << r.world_from_body.theta() << "\n";
  }
}

void writeMapCsv(std::ostream& out, const std::vector<LandmarkEstimate>& landmarks) {
  out.precision(10);
  out << "id,x,y,sxx,sxy,syy\n";
  for (const auto& l : landmarks) {
    out << l.id << "," << l.position_m.x() << "," << l.position_m.y() << "," << l.covariance_m2(0, 0)
        << "," << l.covariance_m2(0, 1) << "," << l.covariance_m2(1, 1) << "\n";
  }
}

void writeTrajectoryCsvFile(const std::string& path, const std::vector<TrajectoryRow>& rows) {
  writeFile(path, [&](std::ostream& out) { writeTrajectoryCsv(out, rows); });
}

void writeMapCsvFile(const std::string& path, const std::vector<LandmarkEstimate>& landmarks) {
  writeFile(path, [&](std::ostream& out) { writeMapCsv(out, landmarks); });
}

}  // namespace tankside::core
