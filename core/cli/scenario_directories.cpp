#include "scenario_directories.h"

#include <system_error>

namespace tankside::cli {

std::vector<std::filesystem::path> scenarioDirectories() {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path().parent_path() / "share" / "tankside" / "scenarios");
    dirs.push_back(exe.parent_path() / "scenarios");
  }
#ifdef TANKSIDE_SCENARIO_DIR
  dirs.emplace_back(TANKSIDE_SCENARIO_DIR);
#endif
  return dirs;
}

}  // namespace tankside::cli
