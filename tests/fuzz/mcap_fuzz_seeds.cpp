// Writes small, valid mission logs (each compression kind, with and without a summary, one cut
// short) as a starting corpus for mcap_reader_fuzz, and message payloads for event_decode_fuzz.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "tankside/core/log/event_codec.h"
#include "tankside/core/log/mcap_writer.h"
#include "tankside/core/log/proto_schema.h"

namespace {

using namespace tankside::core;
using namespace tankside::core::log;

void writeLog(const std::string& path, McapCompression compression, bool summary) {
  McapWriterOptions options;
  options.compression = compression;
  options.chunk_size_bytes = 512;
  options.write_summary = summary;
  McapWriter writer(path, options);
  std::uint16_t schema = 0;
  std::uint16_t channel = 0;
  writer.writeMetadata({"seed", {{"k", "v"}}});
  for (int i = 0; i < 12; ++i) {
    EventHeader h;
    h.capture = Stamp::fromNanoseconds(1'000'000 * i);
    const EncodedEvent e = encodeEvent(HeadingMeasurement{h, 0.1 * i, 0.01});
    if (schema == 0) {
      schema = writer.addSchema(e.descriptor->full_name(), "protobuf",
                                fileDescriptorSetOf(*e.descriptor));
      channel = writer.addChannel(e.topic, "protobuf", schema);
    }
    writer.writeMessage(channel, static_cast<std::uint32_t>(i), 2'000'000ull * i, 1'000'000ull * i,
                        e.data.data(), e.data.size());
  }
  writer.close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: mcap_fuzz_seeds CORPUS_DIR (writes CORPUS_DIR and CORPUS_DIR/../event)\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  writeLog((dir / "none.mcap").string(), McapCompression::kNone, true);
  writeLog((dir / "lz4.mcap").string(), McapCompression::kLz4, true);
  writeLog((dir / "zstd.mcap").string(), McapCompression::kZstd, true);
  writeLog((dir / "no_summary.mcap").string(), McapCompression::kZstd, false);
  std::filesystem::copy_file(dir / "lz4.mcap", dir / "cut.mcap",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(dir / "cut.mcap", std::filesystem::file_size(dir / "cut.mcap") / 2);

  const std::filesystem::path events = dir.parent_path() / "event";
  std::filesystem::create_directories(events);
  EventHeader h;
  h.capture = Stamp::fromSeconds(1.5);
  const std::string heading = encodeEvent(HeadingMeasurement{h, 0.5, 0.0}).data;
  std::ofstream(events / "heading", std::ios::binary) << '\x01' << heading;
  std::cout << "seeds written to " << dir << " and " << events << "\n";
  return 0;
}
