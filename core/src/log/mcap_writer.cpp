#include "tankside/core/log/mcap_writer.h"

#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "tankside/core/version.h"

namespace tankside::core::log {

void McapWriterOptions::check() const {
  if (chunk_size_bytes == 0 || chunk_size_bytes > (1ull << 30)) {
    throw std::invalid_argument("chunk_size_bytes " + std::to_string(chunk_size_bytes) +
                                " is not in [1, 1 GiB]");
  }
  if (chunk_duration_ns <= 0) {
    throw std::invalid_argument("chunk_duration_ns " + std::to_string(chunk_duration_ns) +
                                " must be positive");
  }
}

McapWriter::McapWriter(const std::string& path, McapWriterOptions options)
    : path_(path),
      options_((options.check(), std::move(options))),
      compressor_(options_.compression, options_.zstd_level) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  }
  scratch_.clear();
  appendMagic(scratch_);
  McapHeader header;
  header.profile = options_.profile;
  header.library =
      options_.library.empty() ? std::string("tankside ") + core::kVersion : options_.library;
  appendHeader(scratch_, header);
  writeBytes(scratch_, true);
}

McapWriter::~McapWriter() {
  if (file_ == nullptr) return;
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tankside: %s: closing the mission log failed: %s\n", path_.c_str(),
                 e.what());
  }
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  if (name.empty()) throw std::invalid_argument("a schema needs a name");
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument("schema '" + name + "': all 65535 schema ids are in use");
  }
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_[id] = McapSchema{id, name, encoding, data};
  ++statistics_.schema_count;
  return id;
}

std::uint16_t McapWriter::addChannel(const std::string& topic, const std::string& message_encoding,
                                     std::uint16_t schema_id, const StringMap& metadata) {
  if (topic.empty()) throw std::invalid_argument("a channel needs a topic");
  if (schema_id != 0 && schemas_.count(schema_id) == 0) {
    throw std::invalid_argument("channel '" + topic + "': unknown schema id " +
                                std::to_string(schema_id));
  }
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument("channel '" + topic + "': all 65535 channel ids are in use");
  }
  // Ids from 1, like schemas: some tools treat channel 0 as "unset".
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_[id] = McapChannel{id, schema_id, topic, message_encoding, metadata};
  ++statistics_.channel_count;
  return id;
}

void McapWriter::writeMessage(std::uint16_t channel_id, std::uint32_t sequence,
                              std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                              const void* data, std::size_t size) {
  if (file_ == nullptr) throw std::runtime_error(path_ + ": write after close");
  const auto channel = channels_.find(channel_id);
  if (channel == channels_.end()) {
    throw std::invalid_argument("unknown channel id " + std::to_string(channel_id));
  }
  // A chunk that would span too long closes before this message rather than after it.
  if (chunk_has_messages_ &&
      (log_time_ns > chunk_start_ns_ + static_cast<std::uint64_t>(options_.chunk_duration_ns) ||
       log_time_ns + static_cast<std::uint64_t>(options_.chunk_duration_ns) < chunk_start_ns_)) {
    flushChunk();
  }
  const std::uint16_t schema_id = channel->second.schema_id;
  if (schema_id != 0 && chunk_schemas_.insert(schema_id).second) {
    appendSchema(chunk_records_, schemas_.at(schema_id));
  }
  if (chunk_channels_.insert(channel_id).second) appendChannel(chunk_records_, channel->second);

  McapMessageIndex& index = chunk_indexes_[channel_id];
  index.channel_id = channel_id;
  index.entries.push_back({log_time_ns, chunk_records_.size()});
  appendMessage(chunk_records_, {channel_id, sequence, log_time_ns, publish_time_ns}, data, size);

  if (!chunk_has_messages_) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
    chunk_has_messages_ = true;
  } else {
    chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
    chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  }
  if (statistics_.message_count == 0) {
    statistics_.message_start_time_ns = statistics_.message_end_time_ns = log_time_ns;
  } else {
    statistics_.message_start_time_ns = std::min(statistics_.message_start_time_ns, log_time_ns);
    statistics_.message_end_time_ns = std::max(statistics_.message_end_time_ns, log_time_ns);
  }
  ++statistics_.message_count;
  ++statistics_.channel_message_counts[channel_id];

  if (chunk_records_.size() >= options_.chunk_size_bytes) flushChunk();
}

void McapWriter::writeMetadata(const McapMetadata& metadata) {
  if (file_ == nullptr) throw std::runtime_error(path_ + ": write after close");
  scratch_.clear();
  const std::uint64_t length = appendMetadata(scratch_, metadata);
  metadata_index_.push_back({position_, length, metadata.name});
  writeBytes(scratch_, true);
  ++statistics_.metadata_count;
  // Metadata is written at the start of a mission: it must survive a kill as chunks do.
  if (std::fflush(file_) != 0) throw std::runtime_error(path_ + ": flush failed");
}

void McapWriter::flushChunk() {
  if (file_ == nullptr || chunk_records_.empty()) return;
  McapChunkHeader header;
  header.message_start_time_ns = chunk_has_messages_ ? chunk_start_ns_ : 0;
  header.message_end_time_ns = chunk_has_messages_ ? chunk_end_ns_ : 0;
  header.uncompressed_size = chunk_records_.size();
  header.uncompressed_crc = crc32(chunk_records_.data(), chunk_records_.size());
  header.compression = compressionName(options_.compression);
  compressor_.compress(chunk_records_.data(), chunk_records_.size(), compressed_);

  McapChunkIndex entry;
  entry.message_start_time_ns = header.message_start_time_ns;
  entry.message_end_time_ns = header.message_end_time_ns;
  entry.chunk_start_offset = position_;
  entry.compression = header.compression;
  entry.compressed_size = compressed_.size();
  entry.uncompressed_size = header.uncompressed_size;

  scratch_.clear();
  entry.chunk_length = appendChunk(scratch_, header, compressed_.data(), compressed_.size());
  std::uint64_t index_position = position_ + entry.chunk_length;
  for (const auto& [channel_id, index] : chunk_indexes_) {
    entry.message_index_offsets[channel_id] = index_position;
    const std::uint64_t length = appendMessageIndex(scratch_, index);
    index_position += length;
    entry.message_index_length += length;
  }
  writeBytes(scratch_, true);
  if (std::fflush(file_) != 0) {
    throw std::runtime_error(path_ + ": flush failed: " + std::strerror(errno));
  }
  chunk_index_.push_back(std::move(entry));
  ++statistics_.chunk_count;

  chunk_records_.clear();
  chunk_channels_.clear();
  chunk_schemas_.clear();
  chunk_indexes_.clear();
  chunk_has_messages_ = false;
}

void McapWriter::close() {
  if (file_ == nullptr) return;
  flushChunk();
  scratch_.clear();
  appendDataEnd(scratch_, data_crc_.value());
  writeBytes(scratch_, false);
  writeSummaryAndFooter();
  std::FILE* file = file_;
  file_ = nullptr;
  if (std::fclose(file) != 0) {
    throw std::runtime_error(path_ + ": closing failed: " + std::strerror(errno));
  }
}

void McapWriter::writeSummaryAndFooter() {
  scratch_.clear();
  const std::uint64_t summary_start = position_;
  std::vector<McapSummaryOffset> groups;
  // Groups one opcode's records and notes where the group sits, for the summary offsets.
  auto group = [&](McapOpcode opcode, auto&& append_all) {
    const std::uint64_t start = summary_start + scratch_.size();
    append_all();
    const std::uint64_t length = summary_start + scratch_.size() - start;
    if (length > 0) groups.push_back({static_cast<std::uint8_t>(opcode), start, length});
  };
  if (options_.write_summary) {
    group(McapOpcode::kSchema, [&] {
      for (const auto& [id, schema] : schemas_) appendSchema(scratch_, schema);
    });
    group(McapOpcode::kChannel, [&] {
      for (const auto& [id, channel] : channels_) appendChannel(scratch_, channel);
    });
    group(McapOpcode::kStatistics, [&] { appendStatistics(scratch_, statistics_); });
    group(McapOpcode::kMetadataIndex, [&] {
      for (const McapMetadataIndex& index : metadata_index_) appendMetadataIndex(scratch_, index);
    });
    group(McapOpcode::kChunkIndex, [&] {
      for (const McapChunkIndex& index : chunk_index_) appendChunkIndex(scratch_, index);
    });
  }
  const std::uint64_t summary_length = scratch_.size();
  const std::uint64_t summary_offset_start = summary_start + summary_length;
  for (const McapSummaryOffset& g : groups) appendSummaryOffset(scratch_, g);

  McapFooter footer;
  footer.summary_start = summary_length > 0 ? summary_start : 0;
  footer.summary_offset_start = groups.empty() ? 0 : summary_offset_start;
  // The summary CRC runs from the summary's first byte through the footer's offset fields,
  // so it is computed over the footer as written and patched into its last four bytes.
  const std::size_t footer_at = scratch_.size();
  appendFooter(scratch_, footer);
  if (footer.summary_start != 0) {
    const std::size_t crc_at = footer_at + kRecordPrefixBytes + 16;
    const std::uint32_t crc = crc32(scratch_.data(), crc_at);
    for (std::size_t i = 0; i < 4; ++i) scratch_[crc_at + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  }
  appendMagic(scratch_);
  writeBytes(scratch_, false);
}

void McapWriter::writeBytes(const Bytes& bytes, bool count_in_data_crc) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    const std::string reason = std::strerror(errno);
    std::fclose(file_);
    file_ = nullptr;
    throw std::runtime_error(path_ + ": write failed: " + reason);
  }
  if (count_in_data_crc) data_crc_.update(bytes.data(), bytes.size());
  position_ += bytes.size();
}

}  // namespace tankside::core::log
