#include "tankside/core/log/mcap_record_decoder.h"

#include <algorithm>

namespace tankside::core::log {

namespace {

template <typename T>
T loadLittleEndian(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return static_cast<T>(v);
}

bool finish(const ByteCursor& c, const char* record, std::string& why) {
  if (c.ok()) return true;
  why = std::string(record) + ": " + c.why();
  return false;
}

bool parseStringMap(ByteCursor& c, StringMap& out) {
  ByteCursor inner(nullptr, 0);
  if (!c.prefixed32(inner)) return false;
  while (inner.remaining() > 0) {
    std::string key;
    std::string value;
    if (!inner.string(key) || !inner.string(value)) {
      c.fail("map entry: " + inner.why());
      return false;
    }
    out[std::move(key)] = std::move(value);
  }
  return true;
}

bool parseIdMap(ByteCursor& c, std::map<std::uint16_t, std::uint64_t>& out) {
  ByteCursor inner(nullptr, 0);
  if (!c.prefixed32(inner)) return false;
  if (inner.remaining() % 10 != 0) {
    c.fail("id map of " + std::to_string(inner.remaining()) + " bytes is not whole entries");
    return false;
  }
  while (inner.remaining() > 0) {
    std::uint16_t key = 0;
    std::uint64_t value = 0;
    inner.u16(key);
    inner.u64(value);
    out[key] = value;
  }
  return true;
}

}  // namespace

bool ByteCursor::need(std::uint64_t n, const char* what) {
  if (!ok()) return false;
  if (n > remaining()) {
    fail(std::string(what) + " of " + std::to_string(n) + " bytes exceeds the " +
         std::to_string(remaining()) + " bytes left");
    return false;
  }
  return true;
}

void ByteCursor::fail(std::string why) {
  if (why_.empty()) why_ = why.empty() ? "malformed" : std::move(why);
}

bool ByteCursor::u8(std::uint8_t& v) {
  if (!need(1, "uint8")) return false;
  v = data_[pos_++];
  return true;
}

bool ByteCursor::u16(std::uint16_t& v) {
  if (!need(2, "uint16")) return false;
  v = loadLittleEndian<std::uint16_t>(data_ + pos_);
  pos_ += 2;
  return true;
}

bool ByteCursor::u32(std::uint32_t& v) {
  if (!need(4, "uint32")) return false;
  v = loadLittleEndian<std::uint32_t>(data_ + pos_);
  pos_ += 4;
  return true;
}

bool ByteCursor::u64(std::uint64_t& v) {
  if (!need(8, "uint64")) return false;
  v = loadLittleEndian<std::uint64_t>(data_ + pos_);
  pos_ += 8;
  return true;
}

bool ByteCursor::string(std::string& v) {
  std::uint32_t length = 0;
  if (!u32(length) || !need(length, "string")) return false;
  v.assign(reinterpret_cast<const char*>(data_ + pos_), length);
  pos_ += length;
  return true;
}

bool ByteCursor::prefixed32(ByteCursor& inner) {
  std::uint32_t length = 0;
  if (!u32(length) || !need(length, "length-prefixed field")) return false;
  inner = ByteCursor(data_ + pos_, length);
  pos_ += length;
  return true;
}

bool ByteCursor::skip(std::uint64_t n) {
  if (!need(n, "field")) return false;
  pos_ += static_cast<std::size_t>(n);
  return true;
}

bool parseRecordFrame(const std::uint8_t* prefix, std::uint64_t offset, std::uint64_t region_size,
                      RecordFrame& frame, std::string& why) {
  // Written so that no sum can wrap: offset + 9 <= region_size is checked by subtraction.
  if (offset > region_size || region_size - offset < kRecordPrefixBytes) {
    why = "record prefix cut short (" + std::to_string(region_size - std::min(offset, region_size)) +
          " of 9 bytes)";
    return false;
  }
  frame.opcode = prefix[0];
  frame.offset = offset;
  frame.content_offset = offset + kRecordPrefixBytes;
  frame.content_length = loadLittleEndian<std::uint64_t>(prefix + 1);
  if (frame.content_length > region_size - frame.content_offset) {
    why = opcodeName(frame.opcode) + " record of " + std::to_string(frame.content_length) +
          " bytes runs past the end (" + std::to_string(region_size - frame.content_offset) +
          " bytes left)";
    return false;
  }
  return true;
}

bool parseHeader(ByteCursor c, McapHeader& out, std::string& why) {
  c.string(out.profile);
  c.string(out.library);
  return finish(c, "header", why);
}

bool parseFooter(ByteCursor c, McapFooter& out, std::string& why) {
  c.u64(out.summary_start);
  c.u64(out.summary_offset_start);
  c.u32(out.summary_crc);
  return finish(c, "footer", why);
}

bool parseSchema(ByteCursor c, McapSchema& out, std::string& why) {
  c.u16(out.id);
  c.string(out.name);
  c.string(out.encoding);
  c.string(out.data);
  if (c.ok() && out.id == 0) c.fail("schema id 0 is reserved");
  return finish(c, "schema", why);
}

bool parseChannel(ByteCursor c, McapChannel& out, std::string& why) {
  c.u16(out.id);
  c.u16(out.schema_id);
  c.string(out.topic);
  c.string(out.message_encoding);
  parseStringMap(c, out.metadata);
  return finish(c, "channel", why);
}

bool parseMessageHeader(ByteCursor c, McapMessageHeader& out, std::string& why) {
  c.u16(out.channel_id);
  c.u32(out.sequence);
  c.u64(out.log_time_ns);
  c.u64(out.publish_time_ns);
  return finish(c, "message", why);
}

bool parseChunkHeader(ByteCursor c, McapChunkHeader& out, std::string& why) {
  c.u64(out.message_start_time_ns);
  c.u64(out.message_end_time_ns);
  c.u64(out.uncompressed_size);
  c.u32(out.uncompressed_crc);
  c.string(out.compression);
  c.u64(out.records_size);
  out.records_offset = c.position();
  c.skip(out.records_size);
  return finish(c, "chunk", why);
}

bool parseMessageIndex(ByteCursor c, McapMessageIndex& out, std::string& why) {
  c.u16(out.channel_id);
  ByteCursor inner(nullptr, 0);
  if (c.prefixed32(inner)) {
    if (inner.remaining() % 16 != 0) {
      c.fail("entries of " + std::to_string(inner.remaining()) + " bytes are not whole pairs");
    } else {
      out.entries.resize(inner.remaining() / 16);
      for (McapMessageIndexEntry& e : out.entries) {
        inner.u64(e.log_time_ns);
        inner.u64(e.offset);
      }
    }
  }
  return finish(c, "message index", why);
}

bool parseChunkIndex(ByteCursor c, McapChunkIndex& out, std::string& why) {
  c.u64(out.message_start_time_ns);
  c.u64(out.message_end_time_ns);
  c.u64(out.chunk_start_offset);
  c.u64(out.chunk_length);
  parseIdMap(c, out.message_index_offsets);
  c.u64(out.message_index_length);
  c.string(out.compression);
  c.u64(out.compressed_size);
  c.u64(out.uncompressed_size);
  return finish(c, "chunk index", why);
}

bool parseStatistics(ByteCursor c, McapStatistics& out, std::string& why) {
  c.u64(out.message_count);
  c.u16(out.schema_count);
  c.u32(out.channel_count);
  c.u32(out.attachment_count);
  c.u32(out.metadata_count);
  c.u32(out.chunk_count);
  c.u64(out.message_start_time_ns);
  c.u64(out.message_end_time_ns);
  parseIdMap(c, out.channel_message_counts);
  return finish(c, "statistics", why);
}

bool parseMetadata(ByteCursor c, McapMetadata& out, std::string& why) {
  c.string(out.name);
  parseStringMap(c, out.metadata);
  return finish(c, "metadata", why);
}

bool parseMetadataIndex(ByteCursor c, McapMetadataIndex& out, std::string& why) {
  c.u64(out.offset);
  c.u64(out.length);
  c.string(out.name);
  return finish(c, "metadata index", why);
}

bool parseSummaryOffset(ByteCursor c, McapSummaryOffset& out, std::string& why) {
  c.u8(out.group_opcode);
  c.u64(out.group_start);
  c.u64(out.group_length);
  return finish(c, "summary offset", why);
}

bool parseDataEnd(ByteCursor c, std::uint32_t& data_section_crc, std::string& why) {
  c.u32(data_section_crc);
  return finish(c, "data end", why);
}

std::string opcodeName(std::uint8_t opcode) {
  switch (static_cast<McapOpcode>(opcode)) {
    case McapOpcode::kHeader: return "header";
    case McapOpcode::kFooter: return "footer";
    case McapOpcode::kSchema: return "schema";
    case McapOpcode::kChannel: return "channel";
    case McapOpcode::kMessage: return "message";
    case McapOpcode::kChunk: return "chunk";
    case McapOpcode::kMessageIndex: return "message index";
    case McapOpcode::kChunkIndex: return "chunk index";
    case McapOpcode::kAttachment: return "attachment";
    case McapOpcode::kAttachmentIndex: return "attachment index";
    case McapOpcode::kStatistics: return "statistics";
    case McapOpcode::kMetadata: return "metadata";
    case McapOpcode::kMetadataIndex: return "metadata index";
    case McapOpcode::kSummaryOffset: return "summary offset";
    case McapOpcode::kDataEnd: return "data end";
  }
  static const char* kHex = "0123456789abcdef";
  return std::string("opcode 0x") + kHex[opcode >> 4] + kHex[opcode & 0xF];
}

}  // namespace tankside::core::log
