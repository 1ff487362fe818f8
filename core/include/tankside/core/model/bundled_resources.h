#pragma once
// Where the files shipped with Tankside (scenarios, parameter presets) are found: beside an
// installed program under PREFIX/share/tankside/KIND, beside the program itself in KIND/,
// and in the source tree the program was built from, so that programs work both installed
// and from a build tree.

#include <filesystem>
#include <string>
#include <vector>

namespace tankside::core {

// The directories to look in for `kind` ("scenarios", "presets"), in that order;
// `source_tree_dir` is the source tree's own directory of them.
std::vector<std::filesystem::path> bundledResourceDirectories(const std::string& kind,
                                                              const std::filesystem::path& source_tree_dir);

}  // namespace tankside::core
