#include "tankside/core/review/plot_csv.h"

#include <fstream>
#include <stdexcept>

namespace tankside::core {

namespace {

// Labels are ours ("ekf 2-sigma", "segment 3"), but a comma or quote would break a row.
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

void writePlotCsv(std::ostream& out, const std::vector<Plot>& plots, double t0_s, double t1_s) {
  out.precision(17);
  out << "plot,series,t_s,value\n";
  for (const Plot& plot : plots) {
    for (const TimeSeries& s : plot.series) {
      for (std::size_t i = 0; i < s.t_s.size(); ++i) {
        if (s.t_s[i] < t0_s || s.t_s[i] > t1_s) continue;
        out << csvField(plot.key) << ',' << csvField(s.label) << ',' << s.t_s[i] << ',' << s.value[i] << '\n';
      }
    }
  }
}

void writePlotCsvFile(const std::string& path, const std::vector<Plot>& plots, double t0_s, double t1_s) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  writePlotCsv(out, plots, t0_s, t1_s);
  if (!out) throw std::runtime_error("error writing " + path);
}

}  // namespace tankside::core
