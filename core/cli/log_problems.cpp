#include "log_problems.h"

#include <ostream>

#include "tankside/core/model/input_file.h"

namespace tankside::cli {

std::unique_ptr<core::log::McapReader> openMissionLog(const std::string& path,
                                                      core::log::McapReaderOptions options) {
  // Any size: the reader reads only what it needs.
  core::checkInputFile(path, "mission log", UINT64_MAX);
  return std::make_unique<core::log::McapReader>(core::log::McapReader::open(path, options));
}

nlohmann::json problemList(const std::vector<core::log::McapProblem>& problems) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : problems) list.push_back(p.toString());
  return list;
}

void printProblems(const std::string& command, const std::string& path,
                   const std::vector<std::string>& problems, std::ostream& err) {
  if (problems.empty()) return;
  err << "tankside-cli " << command << ": " << path << ": " << problems.size()
      << (problems.size() == 1 ? " problem" : " problems") << " in the log, skipped:\n";
  for (std::size_t i = 0; i < problems.size() && i < kShownProblems; ++i) {
    err << "  " << core::excerpt(problems[i], 180) << "\n";
  }
  if (problems.size() > kShownProblems) {
    err << "  ... and " << problems.size() - kShownProblems << " more (all in the JSON)\n";
  }
}

void printProblems(const std::string& command, const std::string& path,
                   const std::vector<core::log::McapProblem>& problems, std::ostream& err) {
  std::vector<std::string> text;
  text.reserve(problems.size());
  for (const auto& p : problems) text.push_back(p.toString());
  printProblems(command, path, text, err);
}

std::vector<core::log::McapProblem> allProblems(const core::log::McapReader& reader,
                                                const std::vector<core::log::McapProblem>& read) {
  std::vector<core::log::McapProblem> all = reader.problems();
  all.insert(all.end(), read.begin(), read.end());
  return all;
}

}  // namespace tankside::cli
