#pragma once
// What a reader knows about an MCAP file before reading messages: schemas, channels, where
// the chunks are, statistics and metadata. Taken from the summary section when the file has a
// usable one (a few small reads at the end of the file), otherwise rebuilt by a linear scan
// of the data section, which also finds the end of a file cut short by a killed recorder.
//
// The input is untrusted: everything found wrong is a McapProblem with the file offset of the
// record concerned; nothing here throws for bad bytes.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/log/byte_source.h"
#include "tankside/core/log/mcap_records.h"

namespace tankside::core::log {

struct McapProblem {
  std::uint64_t offset = 0;  // of the record concerned, from the start of the file
  std::string message;
  // "offset 1234: chunk: uncompressed CRC 0x... does not match ..."
  std::string toString() const;
};

struct McapLimits {
  // A chunk claiming more uncompressed bytes than this is refused (and skipped) rather than
  // allocated: hostile files must not exhaust memory. 64 MiB is 16 times the writer's
  // default chunk and holds any single camera frame.
  std::uint64_t max_chunk_bytes = 64ull << 20;
  bool verify_crcs = true;
};

// A message written outside any chunk (files from other writers may have them).
struct McapLooseMessage {
  McapMessageHeader header;
  std::uint64_t offset = 0;  // of the record
  std::uint64_t content_length = 0;
};

struct McapFileIndex {
  McapHeader header;
  bool has_summary = false;   // a usable summary section was read
  bool scanned = false;       // the data section was scanned
  bool data_end_found = false;
  std::optional<bool> data_crc_ok;  // scan only, when the data-end record has a CRC
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::vector<McapChunkIndex> chunks;  // in file order
  std::vector<McapMetadataIndex> metadata;
  std::vector<McapLooseMessage> loose_messages;
  McapStatistics statistics;
  // End of the last whole, well-formed record found by the scan.
  std::uint64_t readable_end = 0;
  std::vector<McapProblem> problems;
};

// Checks the magic at both ends and loads the summary. False (with the reason among the
// problems when there was one) when the file has no usable summary: then scan it.
bool loadIndexFromSummary(const ByteSource& source, const McapLimits& limits, McapFileIndex& index);

// Rebuilds the index by reading every record from the start, decompressing chunks to find
// their channels and count their messages. Stops at the first record that does not fit.
void scanIndex(const ByteSource& source, const McapLimits& limits, McapFileIndex& index);

// Reads the chunk record at `offset` (whole record `length` bytes), decompresses its records
// and checks their CRC. False with a problem naming the chunk's offset otherwise. The
// declared uncompressed size is checked against the limit and against what the compressed
// bytes in the file can hold (the codec's largest ratio, the frame's own content size)
// before anything is allocated from it.
bool readChunkRecords(const ByteSource& source, std::uint64_t offset, std::uint64_t length,
                      const McapLimits& limits, std::vector<std::uint8_t>& records,
                      McapChunkHeader& header, McapProblem& problem);

}  // namespace tankside::core::log
