#pragma once
// What `tankside-cli eval` makes of its runs: the per-filter medians and worst cases, the
// Markdown table, and the whole result object. One run and the merge of shards (`eval
// --merge`) both go through here, so a merged result is the one a single run gives.

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tankside::cli {

// The metrics summarised per filter, in the order of the result's "summary".
const std::vector<std::string>& evalMetricNames();

// {filter: {metric: {"median", "worst"}}} over `runs` (each {"filter", metric...}), for the
// filters named, in that order. A metric no run of a filter has is null. The worst NEES is
// the one farthest from 3 (a consistent 3-DOF pose) on either side.
nlohmann::json summariseEvalRuns(const nlohmann::json& runs, const std::vector<std::string>& filters);

// The result object: scenario, seeds (how many), first_seed (the smallest), filters,
// parameters (the non-default settings the runs used), runs and their summary.
nlohmann::json evalResult(const std::string& scenario, std::int64_t seeds, std::int64_t first_seed,
                          const std::vector<std::string>& filters, const nlohmann::json& parameters,
                          const nlohmann::json& runs);

// The summary of a result as a Markdown table, with a line saying what was run.
void writeEvalTable(const nlohmann::json& result, std::ostream& out);

}  // namespace tankside::cli
