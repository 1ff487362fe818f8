#include "tankside/core/log/mcap_file_index.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <set>

#include "tankside/core/log/crc32.h"
#include "tankside/core/log/mcap_compression.h"
#include "tankside/core/log/mcap_record_decoder.h"

namespace tankside::core::log {

namespace {

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08" PRIx32, v);
  return buf;
}

void addProblem(McapFileIndex& index, std::uint64_t offset, std::string message) {
  index.problems.push_back({offset, std::move(message)});
}

bool hasMagicAt(const std::vector<std::uint8_t>& bytes, std::size_t at) {
  return bytes.size() >= at + kMcapMagic.size() &&
         std::equal(kMcapMagic.begin(), kMcapMagic.end(), bytes.begin() + static_cast<long>(at));
}

// Decompresses and checks the records of a chunk whose content is in memory.
bool decodeChunk(const std::uint8_t* content, std::uint64_t content_length, std::uint64_t offset,
                 const McapLimits& limits, std::vector<std::uint8_t>& records,
                 McapChunkHeader& header, McapProblem& problem) {
  std::string why;
  if (!parseChunkHeader(ByteCursor(content, content_length), header, why)) {
    problem = {offset, why};
    return false;
  }
  if (header.uncompressed_size > limits.max_chunk_bytes) {
    problem = {offset, "chunk claims " + std::to_string(header.uncompressed_size) +
                           " uncompressed bytes, more than the limit of " +
                           std::to_string(limits.max_chunk_bytes) + "; skipped"};
    return false;
  }
  if (!decompressChunk(header.compression, content + header.records_offset, header.records_size,
                       header.uncompressed_size, records, why)) {
    problem = {offset, "chunk: " + why + "; skipped"};
    return false;
  }
  if (limits.verify_crcs && header.uncompressed_crc != 0) {
    const std::uint32_t actual = crc32(records.data(), records.size());
    if (actual != header.uncompressed_crc) {
      problem = {offset, "chunk: CRC " + hex32(actual) + " of the records does not match " +
                             hex32(header.uncompressed_crc) + " in its header; skipped"};
      return false;
    }
  }
  return true;
}

void countMessage(McapStatistics& s, const McapMessageHeader& m) {
  if (s.message_count == 0) {
    s.message_start_time_ns = s.message_end_time_ns = m.log_time_ns;
  } else {
    s.message_start_time_ns = std::min(s.message_start_time_ns, m.log_time_ns);
    s.message_end_time_ns = std::max(s.message_end_time_ns, m.log_time_ns);
  }
  ++s.message_count;
  ++s.channel_message_counts[m.channel_id];
}

// Schema, channel and message records inside a decompressed chunk, for the scan.
// Returns the channels of the chunk's messages.
std::set<std::uint16_t> scanChunkRecords(const std::vector<std::uint8_t>& records,
                                         std::uint64_t chunk_offset, McapFileIndex& index) {
  std::set<std::uint16_t> channels;
  std::uint64_t pos = 0;
  while (pos < records.size()) {
    RecordFrame frame;
    std::string why;
    if (!parseRecordFrame(records.data() + pos, pos, records.size(), frame, why)) {
      addProblem(index, chunk_offset,
                 "chunk: record at uncompressed offset " + std::to_string(pos) + ": " + why +
                     "; rest of the chunk skipped");
      return channels;
    }
    const ByteCursor content(records.data() + frame.content_offset, frame.content_length);
    bool ok = true;
    switch (static_cast<McapOpcode>(frame.opcode)) {
      case McapOpcode::kSchema: {
        McapSchema schema;
        if ((ok = parseSchema(content, schema, why))) index.schemas[schema.id] = std::move(schema);
        break;
      }
      case McapOpcode::kChannel: {
        McapChannel channel;
        if ((ok = parseChannel(content, channel, why))) {
          index.channels[channel.id] = std::move(channel);
        }
        break;
      }
      case McapOpcode::kMessage: {
        McapMessageHeader message;
        if ((ok = parseMessageHeader(content, message, why))) {
          if (index.channels.count(message.channel_id) == 0) {
            ok = false;
            why = "message on channel " + std::to_string(message.channel_id) +
                  " that no channel record defines";
          } else {
            countMessage(index.statistics, message);
            channels.insert(message.channel_id);
          }
        }
        break;
      }
      default:
        break;  // other records may appear in chunks in later format versions
    }
    if (!ok) {
      addProblem(index, chunk_offset,
                 "chunk: record at uncompressed offset " + std::to_string(pos) + ": " + why);
    }
    pos = frame.end();
  }
  return channels;
}

bool parseSummary(const std::vector<std::uint8_t>& bytes, std::uint64_t base, std::uint64_t end,
                  McapFileIndex& index) {
  std::uint64_t pos = 0;
  bool have_statistics = false;
  while (pos < end) {
    RecordFrame frame;
    std::string why;
    bool ok = parseRecordFrame(bytes.data() + pos, pos, end, frame, why);
    if (ok) {
      const ByteCursor content(bytes.data() + frame.content_offset, frame.content_length);
      switch (static_cast<McapOpcode>(frame.opcode)) {
        case McapOpcode::kSchema: {
          McapSchema schema;
          if ((ok = parseSchema(content, schema, why))) index.schemas[schema.id] = schema;
          break;
        }
        case McapOpcode::kChannel: {
          McapChannel channel;
          if ((ok = parseChannel(content, channel, why))) index.channels[channel.id] = channel;
          break;
        }
        case McapOpcode::kChunkIndex: {
          McapChunkIndex chunk;
          if ((ok = parseChunkIndex(content, chunk, why))) index.chunks.push_back(chunk);
          break;
        }
        case McapOpcode::kStatistics:
          ok = parseStatistics(content, index.statistics, why);
          have_statistics = ok;
          break;
        case McapOpcode::kMetadataIndex: {
          McapMetadataIndex metadata;
          if ((ok = parseMetadataIndex(content, metadata, why))) index.metadata.push_back(metadata);
          break;
        }
        default:
          break;
      }
    }
    if (!ok) {
      addProblem(index, base + pos, "summary: " + why + "; scanning the file instead");
      return false;
    }
    pos = frame.end();
  }
  if (!have_statistics) {
    // Without a statistics record the counts per channel are unknown; the scan finds them.
    addProblem(index, base, "summary has no statistics record; scanning the file instead");
    return false;
  }
  return true;
}

void resetIndex(McapFileIndex& index) {
  index.schemas.clear();
  index.channels.clear();
  index.chunks.clear();
  index.metadata.clear();
  index.loose_messages.clear();
  index.statistics = McapStatistics{};
}

// The largest record read whole: a chunk's compressed records never need more room than the
// uncompressed limit and the chunk's own header.
std::uint64_t maxRecordBytes(const McapLimits& limits) { return limits.max_chunk_bytes + (64u << 10); }

// The records whose content the scan parses; the others are only read through.
bool recordContentIsParsed(std::uint8_t opcode) {
  switch (static_cast<McapOpcode>(opcode)) {
    case McapOpcode::kHeader:
    case McapOpcode::kSchema:
    case McapOpcode::kChannel:
    case McapOpcode::kMessage:
    case McapOpcode::kChunk:
    case McapOpcode::kMessageIndex:
    case McapOpcode::kMetadata:
    case McapOpcode::kDataEnd:
      return true;
    default:
      return false;
  }
}

// Reads a record's content in pieces of 1 MiB into the running CRC (or only checks that the
// file holds it, when CRCs are not verified). False when the file ends inside it.
bool streamThrough(const ByteSource& source, const RecordFrame& frame, bool update_crc, Crc32& crc) {
  if (!update_crc) return frame.end() <= source.size();
  constexpr std::uint64_t kPieceBytes = 1ull << 20;
  std::vector<std::uint8_t> piece;
  for (std::uint64_t done = 0; done < frame.content_length;) {
    const std::uint64_t want = std::min(kPieceBytes, frame.content_length - done);
    source.read(frame.content_offset + done, want, piece);
    if (piece.size() != want) return false;
    crc.update(piece.data(), piece.size());
    done += want;
  }
  return true;
}

}  // namespace

std::string McapProblem::toString() const {
  return "offset " + std::to_string(offset) + ": " + message;
}

bool loadIndexFromSummary(const ByteSource& source, const McapLimits& limits,
                          McapFileIndex& index) {
  const std::uint64_t size = source.size();
  std::vector<std::uint8_t> bytes;
  source.read(0, std::min<std::uint64_t>(size, 1u << 16), bytes);
  if (!hasMagicAt(bytes, 0)) return false;
  RecordFrame frame;
  std::string why;
  if (bytes.size() >= 8 + kRecordPrefixBytes &&
      parseRecordFrame(bytes.data() + 8, 8, bytes.size(), frame, why) &&
      frame.opcode == static_cast<std::uint8_t>(McapOpcode::kHeader)) {
    parseHeader(ByteCursor(bytes.data() + frame.content_offset, frame.content_length),
                index.header, why);
  }
  if (size < 8 + kFooterAndMagicBytes) return false;
  const std::uint64_t footer_offset = size - kFooterAndMagicBytes;
  source.read(footer_offset, kFooterAndMagicBytes, bytes);
  if (!hasMagicAt(bytes, kFooterAndMagicBytes - 8)) {
    addProblem(index, size, "no footer at the end: the file was not closed (recorder stopped?)");
    return false;
  }
  McapFooter footer;
  if (!parseRecordFrame(bytes.data(), 0, bytes.size() - 8, frame, why) ||
      frame.opcode != static_cast<std::uint8_t>(McapOpcode::kFooter) ||
      !parseFooter(ByteCursor(bytes.data() + frame.content_offset, frame.content_length), footer,
                   why)) {
    addProblem(index, footer_offset, "the end of the file is not a footer record");
    return false;
  }
  if (footer.summary_start == 0) return false;
  const std::uint64_t summary_end =
      footer.summary_offset_start != 0 ? footer.summary_offset_start : footer_offset;
  if (footer.summary_start < 8 || footer.summary_start > footer_offset ||
      summary_end < footer.summary_start || summary_end > footer_offset) {
    addProblem(index, footer_offset,
               "footer: summary offsets " + std::to_string(footer.summary_start) + ", " +
                   std::to_string(footer.summary_offset_start) + " lie outside the file");
    return false;
  }
  // Summary and summary offsets, plus the footer's offset fields that its CRC covers.
  const std::uint64_t crc_end = footer_offset + kRecordPrefixBytes + 16;
  if (crc_end - footer.summary_start > maxRecordBytes(limits)) {
    addProblem(index, footer.summary_start,
               "summary of " + std::to_string(crc_end - footer.summary_start) +
                   " bytes is beyond the limit of " + std::to_string(maxRecordBytes(limits)) +
                   "; scanning the file instead");
    return false;
  }
  source.read(footer.summary_start, crc_end - footer.summary_start, bytes);
  if (bytes.size() != crc_end - footer.summary_start) return false;
  if (limits.verify_crcs && footer.summary_crc != 0) {
    const std::uint32_t actual = crc32(bytes.data(), bytes.size());
    if (actual != footer.summary_crc) {
      addProblem(index, footer.summary_start,
                 "summary: CRC " + hex32(actual) + " does not match " + hex32(footer.summary_crc) +
                     " in the footer; scanning the file instead");
      return false;
    }
  }
  if (!parseSummary(bytes, footer.summary_start, summary_end - footer.summary_start, index)) {
    resetIndex(index);
    return false;
  }
  for (const McapChunkIndex& chunk : index.chunks) {
    if (chunk.chunk_start_offset < 8 || chunk.chunk_start_offset > footer.summary_start ||
        chunk.chunk_length < kRecordPrefixBytes ||
        chunk.chunk_length > footer.summary_start - chunk.chunk_start_offset) {
      addProblem(index, footer.summary_start,
                 "summary: chunk index points at " + std::to_string(chunk.chunk_start_offset) +
                     "+" + std::to_string(chunk.chunk_length) +
                     ", outside the data section; scanning the file instead");
      resetIndex(index);
      return false;
    }
  }
  std::sort(index.chunks.begin(), index.chunks.end(),
            [](const McapChunkIndex& a, const McapChunkIndex& b) {
              return a.chunk_start_offset < b.chunk_start_offset;
            });
  index.has_summary = true;
  index.readable_end = footer.summary_start;
  return true;
}

void scanIndex(const ByteSource& source, const McapLimits& limits, McapFileIndex& index) {
  resetIndex(index);
  index.scanned = true;
  index.has_summary = false;
  const std::uint64_t size = source.size();
  std::vector<std::uint8_t> bytes;
  source.read(0, 8, bytes);
  if (!hasMagicAt(bytes, 0)) {
    addProblem(index, 0, "not an MCAP file: the magic bytes are missing");
    return;
  }
  Crc32 data_crc;
  data_crc.update(bytes.data(), bytes.size());
  std::uint64_t pos = 8;
  index.readable_end = 8;
  bool last_was_chunk_or_index = false;
  bool cut_short = false;
  std::vector<std::uint8_t> records;
  while (pos < size) {
    source.read(pos, kRecordPrefixBytes, bytes);
    RecordFrame frame;
    std::string why;
    if (!parseRecordFrame(bytes.data(), pos, size, frame, why)) {
      addProblem(index, pos, why + ": the file is cut short; the rest is lost");
      cut_short = true;
      break;
    }
    const std::vector<std::uint8_t> prefix = bytes;
    if (!recordContentIsParsed(frame.opcode) || frame.content_length > maxRecordBytes(limits)) {
      data_crc.update(prefix.data(), prefix.size());
      // An attachment, a summary record or one beyond the limit: its content is never held
      // whole (a hostile file may declare gigabytes), only read through for the data CRC.
      if (recordContentIsParsed(frame.opcode)) {
        addProblem(index, pos,
                   opcodeName(frame.opcode) + " record of " + std::to_string(frame.content_length) +
                       " bytes is beyond the limit of " + std::to_string(maxRecordBytes(limits)) +
                       "; skipped");
      }
      if (frame.opcode == static_cast<std::uint8_t>(McapOpcode::kAttachment)) {
        ++index.statistics.attachment_count;
      }
      if (!streamThrough(source, frame, limits.verify_crcs, data_crc)) {
        addProblem(index, pos, opcodeName(frame.opcode) + " record could not be read whole");
        cut_short = true;
        break;
      }
      last_was_chunk_or_index = false;
      index.readable_end = frame.end();
      pos = frame.end();
      if (frame.opcode == static_cast<std::uint8_t>(McapOpcode::kFooter)) break;
      continue;
    }
    source.read(frame.content_offset, frame.content_length, bytes);
    if (bytes.size() != frame.content_length) {
      addProblem(index, pos, opcodeName(frame.opcode) + " record could not be read whole");
      cut_short = true;
      break;
    }
    const ByteCursor content(bytes.data(), bytes.size());
    bool ok = true;
    bool is_chunk_or_index = false;
    switch (static_cast<McapOpcode>(frame.opcode)) {
      case McapOpcode::kHeader:
        ok = parseHeader(content, index.header, why);
        break;
      case McapOpcode::kSchema: {
        McapSchema schema;
        if ((ok = parseSchema(content, schema, why))) index.schemas[schema.id] = schema;
        break;
      }
      case McapOpcode::kChannel: {
        McapChannel channel;
        if ((ok = parseChannel(content, channel, why))) index.channels[channel.id] = channel;
        break;
      }
      case McapOpcode::kMessage: {
        McapMessageHeader message;
        if ((ok = parseMessageHeader(content, message, why))) {
          if (index.channels.count(message.channel_id) == 0) {
            ok = false;
            why = "message on channel " + std::to_string(message.channel_id) +
                  " that no channel record defines";
          } else {
            index.loose_messages.push_back({message, pos, frame.content_length});
            countMessage(index.statistics, message);
          }
        }
        break;
      }
      case McapOpcode::kChunk: {
        McapChunkHeader header;
        McapProblem problem;
        if (decodeChunk(bytes.data(), bytes.size(), pos, limits, records, header, problem)) {
          McapChunkIndex chunk;
          chunk.message_start_time_ns = header.message_start_time_ns;
          chunk.message_end_time_ns = header.message_end_time_ns;
          chunk.chunk_start_offset = pos;
          chunk.chunk_length = frame.end() - pos;
          chunk.compression = header.compression;
          chunk.compressed_size = header.records_size;
          chunk.uncompressed_size = header.uncompressed_size;
          ++index.statistics.chunk_count;
          chunk.scanned_channels = scanChunkRecords(records, pos, index);
          index.chunks.push_back(std::move(chunk));
          is_chunk_or_index = true;
        } else {
          index.problems.push_back(problem);
        }
        break;
      }
      case McapOpcode::kMessageIndex: {
        McapMessageIndex message_index;
        if ((ok = parseMessageIndex(content, message_index, why)) && last_was_chunk_or_index &&
            !index.chunks.empty()) {
          index.chunks.back().message_index_offsets[message_index.channel_id] = pos;
          index.chunks.back().message_index_length += frame.end() - pos;
          is_chunk_or_index = true;
        }
        break;
      }
      case McapOpcode::kMetadata: {
        McapMetadata metadata;
        if ((ok = parseMetadata(content, metadata, why))) {
          index.metadata.push_back({pos, frame.end() - pos, metadata.name});
          ++index.statistics.metadata_count;
        }
        break;
      }
      case McapOpcode::kDataEnd: {
        std::uint32_t crc = 0;
        if ((ok = parseDataEnd(content, crc, why))) {
          index.data_end_found = true;
          if (limits.verify_crcs && crc != 0) {
            index.data_crc_ok = crc == data_crc.value();
            if (!*index.data_crc_ok) {
              addProblem(index, pos,
                         "data end: CRC " + hex32(data_crc.value()) +
                             " of the data section does not match " + hex32(crc));
            }
          }
        }
        break;
      }
      default:
        break;  // footer or summary records: the data section ended without a data-end record
    }
    if (!ok) addProblem(index, pos, why);
    last_was_chunk_or_index = is_chunk_or_index;
    data_crc.update(prefix.data(), prefix.size());
    data_crc.update(bytes.data(), bytes.size());
    index.readable_end = frame.end();
    pos = frame.end();
    if (index.data_end_found || frame.opcode == static_cast<std::uint8_t>(McapOpcode::kFooter)) {
      break;
    }
  }
  if (!index.data_end_found && !cut_short) {
    addProblem(index, index.readable_end,
               "the data section ends without a data-end record: the file was cut short "
               "after its last whole record");
  }
  index.statistics.schema_count = static_cast<std::uint16_t>(index.schemas.size());
  index.statistics.channel_count = static_cast<std::uint32_t>(index.channels.size());
}

bool readChunkRecords(const ByteSource& source, std::uint64_t offset, std::uint64_t length,
                      const McapLimits& limits, std::vector<std::uint8_t>& records,
                      McapChunkHeader& header, McapProblem& problem) {
  const std::uint64_t max_record_bytes = maxRecordBytes(limits);
  if (length > max_record_bytes) {
    problem = {offset, "chunk of " + std::to_string(length) + " bytes is beyond the limit of " +
                           std::to_string(max_record_bytes) + "; skipped"};
    return false;
  }
  std::vector<std::uint8_t> bytes;
  source.read(offset, length, bytes);
  RecordFrame frame;
  std::string why;
  if (bytes.size() != length || !parseRecordFrame(bytes.data(), 0, bytes.size(), frame, why)) {
    problem = {offset, "chunk: cut short (" + std::to_string(bytes.size()) + " of " +
                           std::to_string(length) + " bytes); skipped"};
    return false;
  }
  if (frame.opcode != static_cast<std::uint8_t>(McapOpcode::kChunk)) {
    problem = {offset, "expected a chunk, found a " + opcodeName(frame.opcode) + " record; skipped"};
    return false;
  }
  return decodeChunk(bytes.data() + frame.content_offset, frame.content_length, offset, limits,
                     records, header, problem);
}

}  // namespace tankside::core::log
