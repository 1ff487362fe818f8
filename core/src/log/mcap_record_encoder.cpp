#include "tankside/core/log/mcap_record_encoder.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace tankside::core::log {

namespace {

template <typename T>
void putInt(Bytes& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(value) >> (8 * i)));
  }
}

void putRaw(Bytes& out, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), p, p + size);
}

// A prefix of uint32 length: strings, maps and arrays cannot exceed 4 GiB by format.
std::uint32_t checkedLength32(std::size_t size, const char* what) {
  if (size > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error(std::string(what) + " of " + std::to_string(size) +
                            " bytes exceeds the 4 GiB MCAP limit");
  }
  return static_cast<std::uint32_t>(size);
}

void putString(Bytes& out, const std::string& s) {
  putInt(out, checkedLength32(s.size(), "string"));
  putRaw(out, s.data(), s.size());
}

// Writes a uint32 byte-length placeholder and returns where it is, for patchLength32.
std::size_t beginLength32(Bytes& out) {
  const std::size_t at = out.size();
  putInt<std::uint32_t>(out, 0);
  return at;
}

void patchLength32(Bytes& out, std::size_t at) {
  const std::uint32_t length = checkedLength32(out.size() - at - 4, "map or array");
  for (std::size_t i = 0; i < 4; ++i) out[at + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

void putStringMap(Bytes& out, const StringMap& map) {
  const std::size_t at = beginLength32(out);
  for (const auto& [key, value] : map) {
    putString(out, key);
    putString(out, value);
  }
  patchLength32(out, at);
}

template <typename V>
void putIdMap(Bytes& out, const std::map<std::uint16_t, V>& map) {
  const std::size_t at = beginLength32(out);
  for (const auto& [key, value] : map) {
    putInt(out, key);
    putInt(out, value);
  }
  patchLength32(out, at);
}

// Opens a record; close() writes its content length and returns the whole record's size.
class RecordScope {
 public:
  RecordScope(Bytes& out, McapOpcode opcode) : out_(out), start_(out.size()) {
    out_.push_back(static_cast<std::uint8_t>(opcode));
    putInt<std::uint64_t>(out_, 0);
  }
  std::uint64_t close() {
    const std::uint64_t content = out_.size() - start_ - kRecordPrefixBytes;
    for (std::size_t i = 0; i < 8; ++i) {
      out_[start_ + 1 + i] = static_cast<std::uint8_t>(content >> (8 * i));
    }
    return out_.size() - start_;
  }

 private:
  Bytes& out_;
  std::size_t start_;
};

}  // namespace

void appendMagic(Bytes& out) { out.insert(out.end(), kMcapMagic.begin(), kMcapMagic.end()); }

std::uint64_t appendHeader(Bytes& out, const McapHeader& header) {
  RecordScope record(out, McapOpcode::kHeader);
  putString(out, header.profile);
  putString(out, header.library);
  return record.close();
}

std::uint64_t appendFooter(Bytes& out, const McapFooter& footer) {
  RecordScope record(out, McapOpcode::kFooter);
  putInt(out, footer.summary_start);
  putInt(out, footer.summary_offset_start);
  putInt(out, footer.summary_crc);
  return record.close();
}

std::uint64_t appendSchema(Bytes& out, const McapSchema& schema) {
  RecordScope record(out, McapOpcode::kSchema);
  putInt(out, schema.id);
  putString(out, schema.name);
  putString(out, schema.encoding);
  putString(out, schema.data);
  return record.close();
}

std::uint64_t appendChannel(Bytes& out, const McapChannel& channel) {
  RecordScope record(out, McapOpcode::kChannel);
  putInt(out, channel.id);
  putInt(out, channel.schema_id);
  putString(out, channel.topic);
  putString(out, channel.message_encoding);
  putStringMap(out, channel.metadata);
  return record.close();
}

std::uint64_t appendMessage(Bytes& out, const McapMessageHeader& header, const void* data,
                            std::size_t size) {
  RecordScope record(out, McapOpcode::kMessage);
  putInt(out, header.channel_id);
  putInt(out, header.sequence);
  putInt(out, header.log_time_ns);
  putInt(out, header.publish_time_ns);
  putRaw(out, data, size);
  return record.close();
}

std::uint64_t appendChunk(Bytes& out, const McapChunkHeader& header, const void* records,
                          std::size_t records_size) {
  RecordScope record(out, McapOpcode::kChunk);
  putInt(out, header.message_start_time_ns);
  putInt(out, header.message_end_time_ns);
  putInt(out, header.uncompressed_size);
  putInt(out, header.uncompressed_crc);
  putString(out, header.compression);
  putInt<std::uint64_t>(out, records_size);
  putRaw(out, records, records_size);
  return record.close();
}

std::uint64_t appendMessageIndex(Bytes& out, const McapMessageIndex& index) {
  RecordScope record(out, McapOpcode::kMessageIndex);
  putInt(out, index.channel_id);
  const std::size_t at = beginLength32(out);
  for (const McapMessageIndexEntry& e : index.entries) {
    putInt(out, e.log_time_ns);
    putInt(out, e.offset);
  }
  patchLength32(out, at);
  return record.close();
}

std::uint64_t appendChunkIndex(Bytes& out, const McapChunkIndex& index) {
  RecordScope record(out, McapOpcode::kChunkIndex);
  putInt(out, index.message_start_time_ns);
  putInt(out, index.message_end_time_ns);
  putInt(out, index.chunk_start_offset);
  putInt(out, index.chunk_length);
  putIdMap(out, index.message_index_offsets);
  putInt(out, index.message_index_length);
  putString(out, index.compression);
  putInt(out, index.compressed_size);
  putInt(out, index.uncompressed_size);
  return record.close();
}

std::uint64_t appendStatistics(Bytes& out, const McapStatistics& s) {
  RecordScope record(out, McapOpcode::kStatistics);
  putInt(out, s.message_count);
  putInt(out, s.schema_count);
  putInt(out, s.channel_count);
  putInt(out, s.attachment_count);
  putInt(out, s.metadata_count);
  putInt(out, s.chunk_count);
  putInt(out, s.message_start_time_ns);
  putInt(out, s.message_end_time_ns);
  putIdMap(out, s.channel_message_counts);
  return record.close();
}

std::uint64_t appendMetadata(Bytes& out, const McapMetadata& metadata) {
  RecordScope record(out, McapOpcode::kMetadata);
  putString(out, metadata.name);
  putStringMap(out, metadata.metadata);
  return record.close();
}

std::uint64_t appendMetadataIndex(Bytes& out, const McapMetadataIndex& index) {
  RecordScope record(out, McapOpcode::kMetadataIndex);
  putInt(out, index.offset);
  putInt(out, index.length);
  putString(out, index.name);
  return record.close();
}

std::uint64_t appendSummaryOffset(Bytes& out, const McapSummaryOffset& offset) {
  RecordScope record(out, McapOpcode::kSummaryOffset);
  putInt(out, offset.group_opcode);
  putInt(out, offset.group_start);
  putInt(out, offset.group_length);
  return record.close();
}

std::uint64_t appendDataEnd(Bytes& out, std::uint32_t data_section_crc) {
  RecordScope record(out, McapOpcode::kDataEnd);
  putInt(out, data_section_crc);
  return record.close();
}

}  // namespace tankside::core::log
