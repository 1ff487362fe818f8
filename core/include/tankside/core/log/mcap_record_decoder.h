#pragma once
// Parses MCAP record contents from untrusted bytes. Every length is checked against the bytes
// that remain before anything is read or allocated, so no input can make a parser read out of
// bounds; a parser returns false with `why` saying what was wrong ("string length 4000000000
// exceeds the 12 bytes left"), never throws on bad input. Unknown trailing fields are ignored,
// as the format allows records to grow.

#include <cstddef>
#include <cstdint>
#include <string>

#include "tankside/core/log/mcap_records.h"

namespace tankside::core::log {

// A read position in a byte range. Each read either succeeds or leaves the cursor failed with
// a reason; later reads then fail too, so a parser can check once at the end.
class ByteCursor {
 public:
  ByteCursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  const std::uint8_t* here() const { return data_ + pos_; }
  bool ok() const { return why_.empty(); }
  const std::string& why() const { return why_; }

  bool u8(std::uint8_t& v);
  bool u16(std::uint16_t& v);
  bool u32(std::uint32_t& v);
  bool u64(std::uint64_t& v);
  bool string(std::string& v);  // uint32 length prefix
  // A uint32 byte-length prefix followed by that many bytes: returns a cursor over them.
  bool prefixed32(ByteCursor& inner);
  bool skip(std::uint64_t n);

  void fail(std::string why);

 private:
  bool need(std::uint64_t n, const char* what);

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string why_;
};

// Where a record sits: its opcode, its first byte and its content.
struct RecordFrame {
  std::uint8_t opcode = 0;
  std::uint64_t offset = 0;          // of the opcode byte
  std::uint64_t content_offset = 0;  // offset + 9
  std::uint64_t content_length = 0;
  std::uint64_t end() const { return content_offset + content_length; }
};

// Reads the 9-byte prefix at `offset` in a region of `region_size` bytes and checks that the
// content fits in it. False with `why` otherwise.
bool parseRecordFrame(const std::uint8_t* prefix, std::uint64_t offset, std::uint64_t region_size,
                      RecordFrame& frame, std::string& why);

bool parseHeader(ByteCursor c, McapHeader& out, std::string& why);
bool parseFooter(ByteCursor c, McapFooter& out, std::string& why);
bool parseSchema(ByteCursor c, McapSchema& out, std::string& why);
bool parseChannel(ByteCursor c, McapChannel& out, std::string& why);
// Reads the fixed fields only; the payload is the rest of the content, from kMessageHeaderBytes.
bool parseMessageHeader(ByteCursor c, McapMessageHeader& out, std::string& why);
bool parseChunkHeader(ByteCursor c, McapChunkHeader& out, std::string& why);
bool parseMessageIndex(ByteCursor c, McapMessageIndex& out, std::string& why);
bool parseChunkIndex(ByteCursor c, McapChunkIndex& out, std::string& why);
bool parseStatistics(ByteCursor c, McapStatistics& out, std::string& why);
bool parseMetadata(ByteCursor c, McapMetadata& out, std::string& why);
bool parseMetadataIndex(ByteCursor c, McapMetadataIndex& out, std::string& why);
bool parseSummaryOffset(ByteCursor c, McapSummaryOffset& out, std::string& why);
bool parseDataEnd(ByteCursor c, std::uint32_t& data_section_crc, std::string& why);

}  // namespace tankside::core::log
