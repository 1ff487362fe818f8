#pragma once
// Runs tankside-cli in-process, as the CLI tests call it.

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli_app.h"
#include "test_output.h"

namespace tankside::cli {

struct Result {
  int code;
  std::string out;
  std::string err;
};

inline Result run(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  const int code = runCli(args, out, err);
  return {code, out.str(), err.str()};
}

// An empty directory for one test's files, below the build tree.
inline std::filesystem::path freshDirectory(const std::string& name) {
  const std::filesystem::path dir = tankside::testing::testOutputDirectory() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace tankside::cli
