#pragma once
// Writes an MCAP file: messages go into chunks (compressed as the options say), each chunk
// followed by its message indexes; close() adds the data-end record, the summary (schemas,
// channels, statistics, metadata and chunk indexes), the summary offsets and the footer.
//
// Every chunk repeats the schema and channel records of the channels it holds and is flushed
// to the system as soon as it is complete, so a writer that is killed leaves a file that is
// readable up to its last whole chunk (the reader's linear scan and `tankside-cli recover`
// take it from there). Times are nanoseconds; not thread-safe (one recorder thread owns it).

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "tankside/core/log/crc32.h"
#include "tankside/core/log/mcap_compression.h"
#include "tankside/core/log/mcap_record_encoder.h"
#include "tankside/core/log/mcap_records.h"

namespace tankside::core::log {

struct McapWriterOptions {
  McapCompression compression = McapCompression::kZstd;
  int zstd_level = 3;
  // A chunk is closed when its uncompressed records reach this size... A seek reads,
  // decompresses and checks one whole chunk, so this bounds its cost: 256 KiB is about four
  // camera frames, while the summary's chunk index stays small (a 1 GB log has about four
  // thousand entries, some 400 kB read once at opening).
  std::uint64_t chunk_size_bytes = 256u << 10;
  // ...or span this much log time, which bounds what a killed recorder loses.
  std::int64_t chunk_duration_ns = 1'000'000'000;
  std::string profile;
  std::string library;  // empty: "tankside <version>"
  // False writes no summary and no footer offsets, as a killed writer would leave it apart
  // from the footer; for tests of the reader's fallback.
  bool write_summary = true;

  // Throws std::invalid_argument naming the first unusable value.
  void check() const;
};

class McapWriter {
 public:
  // Creates (truncates) `path` and writes the magic and header. Throws std::runtime_error
  // naming the path when it cannot be created, std::invalid_argument for bad options.
  McapWriter(const std::string& path, McapWriterOptions options);
  // Closes the file properly if close() was not called; reports a failure on stderr, since a
  // destructor cannot throw.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids start at 1. Throws std::invalid_argument for an empty name or topic, an unknown
  // schema id, or when all 65535 ids are used.
  std::uint16_t addSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  std::uint16_t addChannel(const std::string& topic, const std::string& message_encoding,
                           std::uint16_t schema_id, const StringMap& metadata = {});

  // Throws std::invalid_argument for an unknown channel, std::runtime_error when the file
  // cannot be written (the writer is then closed as far as possible) or after close().
  void writeMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                    std::uint64_t publish_time_ns, const void* data, std::size_t size);
  // A metadata record in the data section (outside chunks), indexed in the summary.
  void writeMetadata(const McapMetadata& metadata);

  // Writes the pending chunk now, if it holds anything.
  void flushChunk();
  void close();
  bool isOpen() const { return file_ != nullptr; }

  const std::string& path() const { return path_; }
  // Bytes in the file so far, plus what the pending chunk would add before compression.
  std::uint64_t bytesWritten() const { return position_; }
  std::uint64_t pendingChunkBytes() const { return chunk_records_.size(); }
  const McapStatistics& statistics() const { return statistics_; }

 private:
  void writeBytes(const Bytes& bytes, bool count_in_data_crc);
  void writeSummaryAndFooter();

  std::string path_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t position_ = 0;
  Crc32 data_crc_;
  ChunkCompressor compressor_;

  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;

  // The chunk being filled.
  Bytes chunk_records_;
  std::set<std::uint16_t> chunk_channels_;  // channels whose records the chunk holds
  std::set<std::uint16_t> chunk_schemas_;
  std::map<std::uint16_t, McapMessageIndex> chunk_indexes_;
  std::uint64_t chunk_start_ns_ = 0;
  std::uint64_t chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;

  Bytes scratch_;
  Bytes compressed_;
  std::vector<McapChunkIndex> chunk_index_;
  std::vector<McapMetadataIndex> metadata_index_;
  McapStatistics statistics_;
};

}  // namespace tankside::core::log
