#pragma once
// Where the bundled scenarios (resources/scenarios/*.yaml) are found.

#include <filesystem>
#include <vector>

namespace tankside::cli {

// Beside an installed binary (../share/tankside/scenarios, ./scenarios), then the source tree.
std::vector<std::filesystem::path> scenarioDirectories();

}  // namespace tankside::cli
