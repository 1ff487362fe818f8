// libFuzzer target: arbitrary bytes as a scenario file. The loader may refuse only with
// ScenarioError ("SOURCE:LINE: reason", the reason under 200 characters); a crash, a hang
// (geometry checks that grow with the square of the vertices), a memory blow-up or any other
// exception is a bug. A scenario it accepts must also pass its own check().
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tankside/core/sim/scenario_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const tankside::core::Scenario scenario = tankside::core::parseScenario(text, "fuzz.yaml");
    scenario.check();
  } catch (const tankside::core::ScenarioError& e) {
    const std::string message = e.what();
    if (message.size() > 200 + 32) {
      std::fprintf(stderr, "reason of %zu characters: %.300s\n", message.size(), message.c_str());
      std::abort();
    }
  }
  return 0;
}
