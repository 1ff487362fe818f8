#pragma once
// The records of an MCAP file (format version 0, the "0" in the magic), as plain structs.
//
// All integers are little-endian on disk; times are uint64 nanoseconds (Tankside writes the
// station's receive time as log time and the vehicle's capture time as publish time). Offsets
// are from the start of the file unless a field says otherwise.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace tankside::core::log {

inline constexpr std::array<std::uint8_t, 8> kMcapMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
// opcode (1) + content length (8).
inline constexpr std::uint64_t kRecordPrefixBytes = 9;
// Footer content: summary_start, summary_offset_start, summary_crc.
inline constexpr std::uint64_t kFooterContentBytes = 20;
// Footer record plus trailing magic: what a reader looks for at the end of a file.
inline constexpr std::uint64_t kFooterAndMagicBytes = kRecordPrefixBytes + kFooterContentBytes + 8;

enum class McapOpcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// "chunk", "message index", ...; "opcode 0x42" for one this format does not define.
std::string opcodeName(std::uint8_t opcode);

using StringMap = std::map<std::string, std::string>;

struct McapHeader {
  std::string profile;
  std::string library;
};

struct McapFooter {
  std::uint64_t summary_start = 0;         // 0: no summary section
  std::uint64_t summary_offset_start = 0;  // 0: no summary offset section
  std::uint32_t summary_crc = 0;           // 0: not computed
};

struct McapSchema {
  std::uint16_t id = 0;  // never 0 in a valid file
  std::string name;      // "foxglove.CompressedImage"
  std::string encoding;  // "protobuf": data is a serialized FileDescriptorSet
  std::string data;
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic;
  std::string message_encoding;  // "protobuf"
  StringMap metadata;
};

// Message header fields; the payload stays where it is (see McapMessageView in the reader).
struct McapMessageHeader {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
};
inline constexpr std::uint64_t kMessageHeaderBytes = 2 + 4 + 8 + 8;

// A chunk's fixed fields; `records_offset` locates the (compressed) records in the file.
struct McapChunkHeader {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;  // 0: not computed
  std::string compression;             // "", "lz4", "zstd"
  std::uint64_t records_size = 0;
  std::uint64_t records_offset = 0;  // within the record content, filled by the parser
};

struct McapMessageIndexEntry {
  std::uint64_t log_time_ns = 0;
  std::uint64_t offset = 0;  // from the start of the uncompressed chunk records
};

struct McapMessageIndex {
  std::uint16_t channel_id = 0;
  std::vector<McapMessageIndexEntry> entries;
};

struct McapChunkIndex {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;  // whole record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
  // Channels whose messages the chunk holds, when a scan decompressed it (a summary's chunk
  // index does not say; its message index offsets do). Lets a read of some topics pass over
  // a chunk without decompressing it again.
  std::optional<std::set<std::uint16_t>> scanned_channels;
};

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct McapMetadata {
  std::string name;
  StringMap metadata;
};

struct McapMetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;  // whole record
  std::string name;
};

struct McapSummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

}  // namespace tankside::core::log
