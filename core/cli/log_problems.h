#pragma once
// What every command that reads a log says about what it skipped: the problems in its JSON
// (all of them) and on stderr (a count and the first few), so that a damaged log never passes
// for a good one.

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tankside/core/log/mcap_reader.h"

namespace tankside::cli {

// Opens a mission log: a regular file (a FIFO, device or directory is refused without being
// opened), MCAP at its start. Throws std::runtime_error "PATH: reason" (the path once).
std::unique_ptr<core::log::McapReader> openMissionLog(const std::string& path,
                                                      core::log::McapReaderOptions options = {});

nlohmann::json problemList(const std::vector<core::log::McapProblem>& problems);

// On stderr: "tankside-cli COMMAND: PATH: N problem(s) in the log, skipped:" and the first
// kShownProblems, each on its own line, then how many more the JSON lists.
inline constexpr std::size_t kShownProblems = 5;
void printProblems(const std::string& command, const std::string& path,
                   const std::vector<std::string>& problems, std::ostream& err);
void printProblems(const std::string& command, const std::string& path,
                   const std::vector<core::log::McapProblem>& problems, std::ostream& err);

// The index's problems (a summary that did not check, a file cut short, chunks refused by
// the scan) followed by those of a read.
std::vector<core::log::McapProblem> allProblems(const core::log::McapReader& reader,
                                                const std::vector<core::log::McapProblem>& read);

}  // namespace tankside::cli
