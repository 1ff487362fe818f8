// Any bytes as a mission log: open (summary or scan), read every message in order, a time
// range and a topic subset, and the metadata. Must never crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "tankside/core/log/mcap_reader.h"

namespace {

using namespace tankside::core::log;

void exercise(const std::uint8_t* data, std::size_t size, bool force_scan) {
  McapReaderOptions options;
  options.force_scan = force_scan;
  options.limits.max_chunk_bytes = 16u << 20;  // keeps a hostile size claim within the RSS limit
  try {
    const McapReader reader(std::make_unique<MemoryByteSource>(data, size), options);
    std::uint64_t checksum = 0;
    reader.readMessages({}, [&](const McapMessageView& m) {
      for (std::size_t i = 0; i < m.size; ++i) checksum += m.data[i];  // touch every byte
      return true;
    });
    McapReadOptions range;
    range.start_ns = reader.statistics().message_start_time_ns + 1;
    range.end_ns = reader.statistics().message_end_time_ns;
    if (!reader.index().channels.empty()) range.topics = {reader.index().channels.begin()->second.topic};
    reader.readMessages(range, [&](const McapMessageView& m) { return m.size < 1'000'000; });
    reader.readMetadata();
    (void)checksum;
  } catch (const std::runtime_error&) {
    // The one documented refusal: the bytes do not start with the MCAP magic.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  exercise(data, size, false);
  exercise(data, size, true);
  return 0;
}
