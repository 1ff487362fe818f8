// libFuzzer target: arbitrary bytes as a parameter preset, against the full registry. The
// parser may refuse only with PresetError ("SOURCE:LINE: reason", the reason under 200
// characters); a crash, a stack overflow (an alias that contains itself), a hang (aliases
// that multiply the walk) or any other exception is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/params/preset_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The registry cannot be copied or moved: defined in place, once.
  static tankside::core::ParameterRegistry registry;
  static const bool defined = (tankside::core::defineCoreParameters(registry), true);
  (void)defined;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    tankside::core::parsePreset(registry, text, "fuzz.yaml");
  } catch (const tankside::core::PresetError& e) {
    const std::string message = e.what();
    // "fuzz.yaml:LINE: " then the reason, which must stay one short line.
    if (message.size() > 200 + 32) {
      std::fprintf(stderr, "reason of %zu characters: %.300s\n", message.size(), message.c_str());
      std::abort();
    }
  }
  return 0;
}
