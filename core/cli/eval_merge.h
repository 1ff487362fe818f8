#pragma once
// `tankside-cli eval --merge RESULT.json...`: shards of one evaluation (the same scenario,
// filters and parameters, disjoint seeds, e.g. `--first-seed 1 --seeds 50` on one machine
// and `--first-seed 51 --seeds 50` on another) combined into the result one run over all
// their seeds gives: the runs in seed order and the summary recomputed from them.

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

namespace tankside::cli {

// Throws std::runtime_error naming the file and what is wrong with it: not an eval result,
// another scenario, filter list or parameter set than the first shard, or a seed that an
// earlier shard already has.
nlohmann::json mergeEvalResults(const std::vector<std::filesystem::path>& files);

}  // namespace tankside::cli
