#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "number_arguments.h"
#include "parameter_arguments.h"
#include "subcommands.h"
#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/eval/rangefinder_accuracy_study.h"
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli laser-study [--frames N] [--dark-frames N] [--seed N] [--condition NAME]...\n"
    "                                [--laser-power DN] [--table] [--params P.yaml] [--set key=value]...\n\n"
    "Measures the rangefinder's accuracy on simulated frames with known wall depths, for the\n"
    "seed paper's method and the refined one on the same frames, per condition: air,\n"
    "clear-water, turbid, veiling-light, caustics, bright-surface, green-distractors, dim-laser,\n"
    "glints. Scored: segments whose true depth lies in 0.4-5 m and varies by less than 3 %\n"
    "across the segment. Lineless: segments with no wall in reach, and every segment of the\n"
    "--dark-frames rendered with the lasers off; a valid reading there is a false one.\n"
    "--laser-power DN: the lines' peak on a mid-grey wall 1 m away (default 2500; the\n"
    "simulator's own default, 700, is too faint to see beyond about 3.5 m under water).\n"
    "Prints JSON (or, with --table, a Markdown table). --frames: per condition (default 60).\n";

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json share(int part, int whole) {
  return whole > 0 ? nlohmann::json(static_cast<double>(part) / whole) : nlohmann::json(nullptr);
}

nlohmann::json statsJson(const core::RangefinderMethodStats& s) {
  return {{"scored_segments", s.scored_segments},
          {"valid_segments", s.valid_segments},
          {"valid_share", s.validShare()},
          {"median_relative_error", number(s.median_relative_error)},
          {"p90_relative_error", number(s.p90_relative_error)},
          {"within_2_sigma", s.within_2_sigma},
          {"lineless_segments", s.lineless_segments},
          {"false_valid", s.false_valid},
          {"mean_elapsed_ms", s.mean_elapsed_ms},
          {"invalid_reasons", s.invalid_reasons},
          {"valid_share_by_depth", {{"below_2m", share(s.band_valid[0], s.band_scored[0])},
                                    {"2m_to_3.5m", share(s.band_valid[1], s.band_scored[1])},
                                    {"above_3.5m", share(s.band_valid[2], s.band_scored[2])}}}};
}

std::string percent(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f %%", decimals, 100.0 * v);
  return text;
}

void tableRow(std::ostream& out, const std::string& condition, const char* method,
              const core::RangefinderMethodStats& s) {
  out << "| " << condition << " | " << method << " | " << s.scored_segments << " | "
      << percent(s.validShare(), 1) << " | " << percent(s.median_relative_error, 2) << " | "
      << percent(s.p90_relative_error, 2) << " | " << percent(s.within_2_sigma, 0) << " | "
      << s.false_valid << " / " << s.lineless_segments << " |\n";
}

}  // namespace

int runLaserStudyCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& /*err*/) {
  std::vector<OptionSpec> options = parameterOptions();
  options.push_back({"--frames", true, false});
  options.push_back({"--dark-frames", true, false});
  options.push_back({"--seed", true, false});
  options.push_back({"--condition", true, true});
  options.push_back({"--table", false, false});
  options.push_back({"--laser-power", true, false});
  CommandLine command_line("laser-study", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(0, 0, "no positional arguments");
  auto count = [&](const char* name, int fallback, int low) {
    return static_cast<int>(wholeNumberOption(command_line, "laser-study", name, fallback, low, 100000));
  };

  core::RangefinderStudyOptions study;
  study.frames_per_condition = count("--frames", study.frames_per_condition, 1);
  study.dark_frames_per_condition = count("--dark-frames", study.dark_frames_per_condition, 0);
  study.seed = static_cast<std::uint64_t>(count("--seed", 1, 0));
  study.laser_peak_dn_at_1m = count("--laser-power", static_cast<int>(study.laser_peak_dn_at_1m), 1);

  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  applyParameterArguments(command_line, registry);
  const core::LaserRangefinderOptions base = core::laserOptionsFrom(registry);

  std::vector<core::RangefinderCondition> conditions = core::standardRangefinderConditions();
  const std::vector<std::string> wanted = command_line.values("--condition");
  if (!wanted.empty()) {
    std::vector<core::RangefinderCondition> chosen;
    for (const std::string& name : wanted) {
      const auto it = std::find_if(conditions.begin(), conditions.end(),
                                   [&](const core::RangefinderCondition& c) { return c.name == name; });
      if (it == conditions.end()) throw UsageError("laser-study: unknown condition '" + name + "'");
      chosen.push_back(*it);
    }
    conditions = chosen;
  }
  const core::RangefinderStudyResult result = core::runRangefinderStudy(study, base, conditions);

  if (command_line.has("--table")) {
    out << "| condition | method | scored | valid | median error | 90th pct | within 2 sigma | false valid / lineless |\n"
           "|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : result.conditions) {
      tableRow(out, c.condition, "paper", c.paper);
      tableRow(out, c.condition, "refined", c.refined);
    }
    tableRow(out, "**all**", "paper", result.overall.paper);
    tableRow(out, "**all**", "refined", result.overall.refined);
    return kExitOk;
  }
  nlohmann::json conditions_json = nlohmann::json::array();
  for (const auto& c : result.conditions) {
    conditions_json.push_back({{"condition", c.condition}, {"paper", statsJson(c.paper)}, {"refined", statsJson(c.refined)}});
  }
  out << nlohmann::json{{"frames_per_condition", study.frames_per_condition},
                        {"dark_frames_per_condition", study.dark_frames_per_condition},
                        {"seed", study.seed},
                        {"conditions", conditions_json},
                        {"overall", {{"paper", statsJson(result.overall.paper)}, {"refined", statsJson(result.overall.refined)}}}}
             .dump()
      << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
