#include "tankside/core/params/bundled_presets.h"

#include <algorithm>
#include <system_error>

#include "tankside/core/model/bundled_resources.h"
#include "tankside/core/model/input_file.h"

namespace tankside::core {

std::vector<std::filesystem::path> bundledPresetDirectories() {
  return bundledResourceDirectories("presets", TANKSIDE_PRESET_DIR);
}

std::vector<std::string> bundledPresetNames(const std::vector<std::filesystem::path>& directories) {
  std::vector<std::string> names;
  for (const auto& dir : directories) {
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code type_ec;
      if (it->path().extension() == ".yaml" && it->is_regular_file(type_ec)) {
        names.push_back(it->path().stem().string());
      }
    }
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::filesystem::path resolvePreset(std::string_view name_or_path,
                                    const std::vector<std::filesystem::path>& directories) {
  const std::filesystem::path given(name_or_path);
  std::error_code ec;
  if (std::filesystem::exists(given, ec)) return given;
  // A bare name (no directory, no extension) may be a bundled preset.
  const bool bare = !name_or_path.empty() && given.filename() == given && !given.has_extension();
  if (bare) {
    for (const auto& dir : directories) {
      const std::filesystem::path candidate = dir / (std::string(name_or_path) + ".yaml");
      if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
    }
  }
  std::string known;
  for (const std::string& name : bundledPresetNames(directories)) known += (known.empty() ? "" : ", ") + name;
  throw InputFileError(excerpt(name_or_path, 200) + ": no such preset file" +
                       (bare ? std::string(" or bundled preset") : std::string()) + " (bundled presets: " +
                       (known.empty() ? std::string("none found") : known) + ")");
}

}  // namespace tankside::core
