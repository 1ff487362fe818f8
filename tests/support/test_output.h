#pragma once
// Where tests write their files: below the build tree, so that two builds' suites running at
// once on one machine never share a file.

#include <filesystem>

namespace tankside::testing {

inline std::filesystem::path testOutputDirectory() {
  const std::filesystem::path dir = std::filesystem::path(TANKSIDE_BINARY_DIR) / "test-output";
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace tankside::testing
