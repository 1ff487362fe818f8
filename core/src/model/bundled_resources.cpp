#include "tankside/core/model/bundled_resources.h"

#include <system_error>

namespace tankside::core {

std::vector<std::filesystem::path> bundledResourceDirectories(const std::string& kind,
                                                              const std::filesystem::path& source_tree_dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path().parent_path() / "share" / "tankside" / kind);
    dirs.push_back(exe.parent_path() / kind);
  }
  dirs.push_back(source_tree_dir);
  return dirs;
}

}  // namespace tankside::core
