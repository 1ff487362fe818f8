#include "eval_merge.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include "eval_summary.h"
#include "tankside/core/model/input_file.h"

namespace tankside::cli {

namespace {

// Eval results of many thousand seeds stay far below this.
constexpr std::uint64_t kMaxResultBytes = 256ull << 20;

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& why) {
  throw std::runtime_error(file.string() + ": " + why);
}

const nlohmann::json& member(const nlohmann::json& object, const char* key, nlohmann::json::value_t type,
                             const std::filesystem::path& file) {
  const auto found = object.find(key);
  if (found == object.end()) refuse(file, std::string("not an eval result (no \"") + key + "\")");
  const bool number_wanted = type == nlohmann::json::value_t::number_integer;
  if (number_wanted ? !found->is_number_integer() : found->type() != type) {
    refuse(file, std::string("not an eval result (\"") + key + "\" has the wrong type)");
  }
  return *found;
}

}  // namespace

nlohmann::json mergeEvalResults(const std::vector<std::filesystem::path>& files) {
  if (files.empty()) throw std::runtime_error("--merge needs at least one eval result");
  std::string scenario;
  std::vector<std::string> filters;
  nlohmann::json parameters;
  std::map<std::int64_t, std::filesystem::path> seen;  // seed -> the shard that has it
  std::vector<nlohmann::json> runs;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::filesystem::path& file = files[i];
    const std::string text = core::readInputFile(file, "eval result", kMaxResultBytes);
    nlohmann::json shard;
    try {
      shard = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      refuse(file, std::string("not JSON (") + e.what() + ")");
    }
    if (!shard.is_object()) refuse(file, "not an eval result (not a JSON object)");
    using T = nlohmann::json::value_t;
    const std::string shard_scenario = member(shard, "scenario", T::string, file).get<std::string>();
    const nlohmann::json& shard_filters = member(shard, "filters", T::array, file);
    const nlohmann::json& shard_parameters = member(shard, "parameters", T::object, file);
    const nlohmann::json& shard_runs = member(shard, "runs", T::array, file);
    std::vector<std::string> names;
    for (const auto& f : shard_filters) {
      if (!f.is_string()) refuse(file, "not an eval result (a filter name is not text)");
      names.push_back(f.get<std::string>());
    }
    if (i == 0) {
      scenario = shard_scenario;
      filters = names;
      parameters = shard_parameters;
    } else {
      const std::string first = files.front().string();
      if (shard_scenario != scenario) {
        refuse(file, "scenario '" + shard_scenario + "', where " + first + " has '" + scenario + "'");
      }
      if (names != filters) refuse(file, "other filters than " + first + " (" + shard_filters.dump() + ")");
      if (shard_parameters != parameters) {
        refuse(file, "other parameters than " + first + " (" + shard_parameters.dump() + " against " +
                         parameters.dump() + ")");
      }
    }
    std::map<std::int64_t, bool> in_this_shard;
    for (const auto& run : shard_runs) {
      if (!run.is_object()) refuse(file, "not an eval result (a run is not an object)");
      const std::int64_t seed = member(run, "seed", T::number_integer, file).get<std::int64_t>();
      const std::string filter = member(run, "filter", T::string, file).get<std::string>();
      if (std::find(filters.begin(), filters.end(), filter) == filters.end()) {
        refuse(file, "a run of filter '" + filter + "', which its \"filters\" do not list");
      }
      if (const auto earlier = seen.find(seed); earlier != seen.end()) {
        refuse(file, "seed " + std::to_string(seed) + " is in " + earlier->second.string() + " too");
      }
      in_this_shard[seed] = true;
      runs.push_back(run);
    }
    for (const auto& [seed, unused] : in_this_shard) seen[seed] = file;
  }
  // Seed order, and within a seed the filters' order: the order one run prints them in.
  std::stable_sort(runs.begin(), runs.end(), [&](const nlohmann::json& a, const nlohmann::json& b) {
    const auto sa = a.at("seed").get<std::int64_t>();
    const auto sb = b.at("seed").get<std::int64_t>();
    if (sa != sb) return sa < sb;
    const auto rank = [&](const nlohmann::json& r) {
      return std::find(filters.begin(), filters.end(), r.at("filter").get<std::string>()) - filters.begin();
    };
    return rank(a) < rank(b);
  });
  nlohmann::json all = nlohmann::json::array();
  for (auto& run : runs) all.push_back(std::move(run));
  const std::int64_t first_seed = seen.empty() ? 0 : seen.begin()->first;
  return evalResult(scenario, static_cast<std::int64_t>(seen.size()), first_seed, filters, parameters, all);
}

}  // namespace tankside::cli
