#pragma once
// The parameter presets shipped with Tankside (resources/presets, installed under
// PREFIX/share/tankside/presets), named on the command line without their path:
// `--params paper-method` loads paper-method.yaml from the first bundled directory that has it.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tankside::core {

std::vector<std::filesystem::path> bundledPresetDirectories();

// The names (without .yaml) of the presets in `directories`, sorted, each once.
std::vector<std::string> bundledPresetNames(const std::vector<std::filesystem::path>& directories);

// `name_or_path` itself when it names an existing file (or anything else that exists there,
// for the preset reader to refuse with its reason), else NAME.yaml from the first directory
// that has it. Throws InputFileError naming what was asked and the presets there are.
std::filesystem::path resolvePreset(std::string_view name_or_path,
                                    const std::vector<std::filesystem::path>& directories);

}  // namespace tankside::core
