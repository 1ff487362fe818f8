#include "eval_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tankside::cli {

namespace {

std::string cell(const nlohmann::json& summary, const std::string& metric, int decimals) {
  const auto& m = summary.at(metric);
  if (m.at("median").is_null()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f / %.*f", decimals, m.at("median").get<double>(), decimals,
                m.at("worst").get<double>());
  return text;
}

}  // namespace

const std::vector<std::string>& evalMetricNames() {
  static const std::vector<std::string> names = {"ate_rmse_m", "rmse_unaligned_m", "max_error_m",
                                                 "final_error_m", "nees_mean"};
  return names;
}

nlohmann::json summariseEvalRuns(const nlohmann::json& runs, const std::vector<std::string>& filters) {
  nlohmann::json summary = nlohmann::json::object();
  for (const std::string& filter : filters) {
    nlohmann::json per_metric = nlohmann::json::object();
    for (const std::string& metric : evalMetricNames()) {
      std::vector<double> v;
      for (const auto& run : runs) {
        if (run.at("filter") != filter) continue;
        const auto found = run.find(metric);
        if (found != run.end() && found->is_number()) v.push_back(found->get<double>());
      }
      if (v.empty()) {
        per_metric[metric] = {{"median", nullptr}, {"worst", nullptr}};
        continue;
      }
      std::sort(v.begin(), v.end());
      const std::size_t n = v.size();
      const double median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
      double worst = v.back();
      if (metric == "nees_mean") {
        worst = std::abs(std::log(v.front() / 3.0)) > std::abs(std::log(v.back() / 3.0)) ? v.front() : v.back();
      }
      per_metric[metric] = {{"median", median}, {"worst", worst}};
    }
    summary[filter] = per_metric;
  }
  return summary;
}

nlohmann::json evalResult(const std::string& scenario, std::int64_t seeds, std::int64_t first_seed,
                          const std::vector<std::string>& filters, const nlohmann::json& parameters,
                          const nlohmann::json& runs) {
  return {{"scenario", scenario},   {"seeds", seeds}, {"first_seed", first_seed},
          {"filters", filters},     {"parameters", parameters}, {"runs", runs},
          {"summary", summariseEvalRuns(runs, filters)}};
}

void writeEvalTable(const nlohmann::json& result, std::ostream& out) {
  const nlohmann::json& summary = result.at("summary");
  out << "| filter | ATE (median / worst) m | max error m | final error m | mean NEES |\n"
         "|---|---|---|---|---|\n";
  for (const auto& filter : result.at("filters")) {
    const nlohmann::json& s = summary.at(filter.get<std::string>());
    out << "| " << filter.get<std::string>() << " | " << cell(s, "ate_rmse_m", 3) << " | "
        << cell(s, "max_error_m", 3) << " | " << cell(s, "final_error_m", 3) << " | "
        << cell(s, "nees_mean", 2) << " |\n";
  }
  // Merged shards need not cover one unbroken range of seeds.
  std::vector<std::int64_t> seeds;
  for (const auto& run : result.at("runs")) seeds.push_back(run.at("seed").get<std::int64_t>());
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  const std::int64_t count = result.at("seeds").get<std::int64_t>();
  const std::int64_t first = result.at("first_seed").get<std::int64_t>();
  const bool unbroken = seeds.empty() || seeds.back() - seeds.front() + 1 == static_cast<std::int64_t>(seeds.size());
  out << "\n" << count << " seeds " << (unbroken ? "from " + std::to_string(first)
                                                 : "between " + std::to_string(first) + " and " +
                                                       std::to_string(seeds.back()))
      << ", scenario " << result.at("scenario").get<std::string>()
      << "; the 95 % chi-square band of a 3-DOF NEES is [0.216, 9.35].\n";
}

}  // namespace tankside::cli
