// `tankside-cli compare LOG --params A.yaml --params-b B.yaml [options of slam]`: the same log
// through the whole pipeline twice, once with each parameter set, and both metric sets side
// by side (JSON, or Markdown with --table). The runs are `slam`'s own (slam_run.h).
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "input_files.h"
#include "log_problems.h"
#include "slam_run.h"
#include "subcommands.h"
#include "tankside/core/model/input_file.h"
#include "tankside/core/params/preset_file.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/review/log_comparison.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli compare LOG [--params A.yaml]... [--set key=value]...\n"
    "                    [--params-b B.yaml]... [--set-b key=value]...\n"
    "                    [--filter F] [--filter-b F] [--known-ids] [--init-from-truth] [--seed N] [--table]\n\n"
    "Runs LOG through the whole pipeline twice, as `slam` does: set A from the defaults, every\n"
    "--params and --set; set B from the defaults, every --params-b and --set-b. --filter\n"
    "(ekf|fastslam|deadreckon) applies to both, --filter-b to B alone (EKF against FastSLAM);\n"
    "without them each set's slam.filter decides. --known-ids, --init-from-truth and --seed\n"
    "apply to both runs. Prints one JSON object {\"log\",\"a\",\"b\",\"difference\"}: each run's\n"
    "parameters that differ from the defaults and its `slam` result, and B minus A of each\n"
    "metric; --table prints the metrics as a Markdown table instead.\n";

// The values of `registry` that differ from their defaults, as text.
nlohmann::json changedValues(const core::ParameterRegistry& registry) {
  nlohmann::json out = nlohmann::json::object();
  const auto values = registry.values();
  for (const core::ParameterSpec& spec : registry.specs()) {
    const core::ParameterValue& v = values.at(spec.name);
    if (!(v == spec.default_value)) out[spec.name] = core::formatParameterValue(v);
  }
  return out;
}

void buildSet(core::ParameterRegistry& registry, const std::vector<std::string>& presets,
              const std::vector<std::string>& assignments, const std::optional<std::string>& filter,
              const std::optional<std::string>& seed, const char* set_option) {
  core::defineCoreParameters(registry);
  for (const std::string& path : presets) core::loadPresetFile(registry, path);
  for (const std::string& assignment : assignments) {
    try {
      registry.applyAssignment(assignment);
    } catch (const core::ParameterError& e) {
      throw core::ParameterError(std::string(set_option) + " " + e.what());
    }
  }
  if (filter) registry.setFromText("slam.filter", *filter);
  if (seed) registry.setFromText("fastslam.seed", *seed);
}

std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "-";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) {
    std::ostringstream out;
    out << std::setprecision(4) << v.get<double>();
    return out.str();
  }
  return v.is_string() ? v.get<std::string>() : v.dump();
}

}  // namespace

int runCompareCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = logRunOptions();
  options.push_back({"--params-b", true, true});
  options.push_back({"--set-b", true, true});
  options.push_back({"--filter", true, false});
  options.push_back({"--filter-b", true, false});
  options.push_back({"--table", false, false});
  CommandLine command_line("compare", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(1, 1, "one LOG file");
  const std::string input = command_line.positionals().front();
  checkSeedOption(command_line, "compare");

  const std::optional<std::string> seed = command_line.value("--seed");
  const std::optional<std::string> filter = command_line.value("--filter");
  core::ParameterRegistry a;
  buildSet(a, command_line.values("--params"), command_line.values("--set"), filter, seed, "--set");
  core::ParameterRegistry b;
  const std::optional<std::string> filter_b = command_line.value("--filter-b");
  buildSet(b, command_line.values("--params-b"), command_line.values("--set-b"), filter_b ? filter_b : filter, seed,
           "--set-b");

  SlamRunRequest request;
  request.inputs = inputFiles(command_line);
  for (const std::string& path : command_line.values("--params-b")) request.inputs.emplace_back(path);
  request.known_ids = command_line.has("--known-ids");
  request.init_from_truth = command_line.has("--init-from-truth");
  const SlamRun run_a = runSlamOnLog(input, a, request);
  const SlamRun run_b = runSlamOnLog(input, b, request);

  nlohmann::json result;
  result["log"] = input;
  result["a"] = {{"params", command_line.values("--params")}, {"changed", changedValues(a)}, {"result", run_a.result}};
  result["b"] = {{"params", command_line.values("--params-b")}, {"changed", changedValues(b)}, {"result", run_b.result}};
  nlohmann::json difference = nlohmann::json::object();
  for (const auto& [key, label] : core::comparisonMetrics()) {
    const nlohmann::json& va = run_a.result.contains(key) ? run_a.result.at(key) : nlohmann::json();
    const nlohmann::json& vb = run_b.result.contains(key) ? run_b.result.at(key) : nlohmann::json();
    difference[key] = va.is_number() && vb.is_number() ? nlohmann::json(vb.get<double>() - va.get<double>())
                                                       : nlohmann::json(nullptr);
  }
  result["difference"] = difference;

  if (command_line.has("--table")) {
    out << "| metric | A (" << cell(run_a.result.at("filter")) << ") | B (" << cell(run_b.result.at("filter"))
        << ") | B - A |\n|---|---|---|---|\n";
    for (const auto& [key, label] : core::comparisonMetrics()) {
      out << "| " << label << " | " << cell(run_a.result.value(key, nlohmann::json())) << " | "
          << cell(run_b.result.value(key, nlohmann::json())) << " | " << cell(difference.at(key)) << " |\n";
    }
  } else {
    out << result.dump() << "\n";
  }
  for (const auto& [name, run] : {std::pair{"A", &run_a}, std::pair{"B", &run_b}}) {
    for (const auto& n : run->result.at("notes")) {
      err << "tankside-cli compare: " << name << ": " << core::excerpt(n.get<std::string>(), 300) << "\n";
    }
  }
  printProblems("compare", input, run_a.problems, err);
  if (run_a.events == 0 && !run_a.problems.empty()) {
    err << "tankside-cli compare: " << input << ": no event of the log could be read\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace tankside::cli
