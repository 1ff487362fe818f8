// libFuzzer target: arbitrary bytes as an rblog text log. The reader may refuse the input
// only with RblogError (FILE:LINE: reason); anything else escaping, a crash or a sanitizer
// report is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "tankside/core/log/rblog_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  tankside::core::RblogReader reader(in, "fuzz.rblog");
  try {
    while (reader.next()) {
    }
  } catch (const tankside::core::RblogError&) {
    // The expected refusal of malformed input.
  }
  return 0;
}
