#pragma once
// Parameter preset files (YAML).
//
// A preset nests groups as mappings or uses dotted keys, or both:
//
//   laser:
//     threshold: 40        # minimum green value of a laser-line maximum
//   vo.resample_factor: 4
//
// Loading is all or nothing: an unknown key, a malformed value or a YAML syntax error is
// reported as "FILE:LINE: reason" and nothing is applied.

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tankside/core/params/parameter_registry.h"

namespace tankside::core {

// A preset that cannot be used. what() is "SOURCE:LINE: reason" (LINE is 1-based).
class PresetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses preset text against the registry's specs without changing it. `source_name` names
// the text in messages (usually the file path).
std::vector<std::pair<std::string, ParameterValue>> parsePreset(const ParameterRegistry& registry,
                                                                std::string_view text,
                                                                std::string_view source_name);

// Reads and applies a preset file; returns how many values it set. Only a regular file of
// at most kMaxTextFileBytes is read (a directory, FIFO or device is refused), holding one
// YAML document, nested at most 8 levels and with at most 10000 entries (aliases counted
// where they are used, so an alias that contains itself is refused, not walked for ever).
std::size_t loadPresetFile(ParameterRegistry& registry, const std::filesystem::path& path);

// The registry's values as preset text, grouped, each with its description, unit and range
// as a comment. With only_changed, values equal to their default are left out.
std::string formatPreset(const ParameterRegistry& registry, bool only_changed = false);

// Writes formatPreset() to `path` through a temporary file, so a failed write leaves any
// previous file intact; refuses a `path` that is one of `inputs` (the presets just read, say)
// through any link. Throws PresetError naming the path.
void savePresetFile(const ParameterRegistry& registry, const std::filesystem::path& path,
                    bool only_changed = false,
                    const std::vector<std::filesystem::path>& inputs = {});

}  // namespace tankside::core
