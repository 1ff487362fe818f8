#include "tankside/core/log/mcap_reader.h"

#include <algorithm>
#include <queue>
#include <set>
#include <stdexcept>

#include "tankside/core/log/mcap_record_decoder.h"
#include "tankside/core/model/input_file.h"

namespace tankside::core::log {

namespace {

// A selected message waiting for its turn in the merge; it keeps its chunk's bytes alive.
struct Pending {
  std::uint64_t log_time_ns = 0;
  std::uint64_t order = 0;  // arrival order, which breaks ties in log time
  std::shared_ptr<const std::vector<std::uint8_t>> bytes;
  std::size_t payload_offset = 0;
  std::size_t payload_size = 0;
  std::uint64_t source_offset = 0;
  McapMessageHeader header;
};

struct LaterFirst {
  bool operator()(const Pending& a, const Pending& b) const {
    if (a.log_time_ns != b.log_time_ns) return a.log_time_ns > b.log_time_ns;
    return a.order > b.order;
  }
};

// A chunk or a loose message, to be read when the merge reaches its start time.
struct Source {
  std::uint64_t start_ns = 0;
  std::uint64_t offset = 0;
  const McapChunkIndex* chunk = nullptr;          // either this...
  const McapLooseMessage* loose = nullptr;        // ...or this
};

class Merger {
 public:
  Merger(const McapReadOptions& options, const std::set<std::uint16_t>* wanted,
         McapReadReport& report)
      : options_(options), wanted_(wanted), report_(report) {}

  bool selected(const McapMessageHeader& m) const {
    return m.log_time_ns >= options_.start_ns && m.log_time_ns <= options_.end_ns &&
           (wanted_ == nullptr || wanted_->count(m.channel_id) > 0);
  }

  // Queues the selected messages among the records in `bytes` (a chunk's, or one record).
  void addRecords(std::shared_ptr<const std::vector<std::uint8_t>> bytes, std::uint64_t offset,
                  const McapFileIndex& index) {
    std::uint64_t pos = 0;
    while (pos < bytes->size()) {
      RecordFrame frame;
      std::string why;
      if (!parseRecordFrame(bytes->data() + pos, pos, bytes->size(), frame, why)) {
        report_.problems.push_back({offset, "record at uncompressed offset " +
                                                std::to_string(pos) + ": " + why +
                                                "; rest of the chunk skipped"});
        return;
      }
      if (frame.opcode == static_cast<std::uint8_t>(McapOpcode::kMessage)) {
        McapMessageHeader m;
        if (!parseMessageHeader(ByteCursor(bytes->data() + frame.content_offset,
                                           frame.content_length),
                                m, why)) {
          report_.problems.push_back({offset, why});
        } else if (index.channels.count(m.channel_id) == 0) {
          report_.problems.push_back({offset, "message on channel " + std::to_string(m.channel_id) +
                                                  " that no channel record defines; skipped"});
        } else if (selected(m)) {
          Pending p;
          p.log_time_ns = m.log_time_ns;
          p.order = next_order_++;
          p.bytes = bytes;
          p.payload_offset = static_cast<std::size_t>(frame.content_offset + kMessageHeaderBytes);
          p.payload_size = static_cast<std::size_t>(frame.content_length - kMessageHeaderBytes);
          p.header = m;
          p.source_offset = offset;
          queue_.push(std::move(p));
        }
      }
      pos = frame.end();
    }
  }

  bool empty() const { return queue_.empty(); }
  std::uint64_t nextTime() const { return queue_.top().log_time_ns; }
  Pending pop() {
    Pending p = queue_.top();
    queue_.pop();
    return p;
  }

 private:
  const McapReadOptions& options_;
  const std::set<std::uint16_t>* wanted_;
  McapReadReport& report_;
  std::priority_queue<Pending, std::vector<Pending>, LaterFirst> queue_;
  std::uint64_t next_order_ = 0;
};

}  // namespace

McapReader McapReader::open(const std::string& path, McapReaderOptions options) {
  auto source = std::make_unique<FileByteSource>(path);  // its errors name the path
  try {
    return McapReader(std::move(source), options);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

McapReader::McapReader(std::unique_ptr<ByteSource> source, McapReaderOptions options)
    : source_(std::move(source)), options_(options) {
  std::vector<std::uint8_t> magic;
  source_->read(0, kMcapMagic.size(), magic);
  if (magic.size() != kMcapMagic.size() ||
      !std::equal(magic.begin(), magic.end(), kMcapMagic.begin())) {
    throw std::runtime_error("not an MCAP file (its first bytes are not the MCAP magic)");
  }
  const bool summary_usable =
      !options_.force_scan && loadIndexFromSummary(*source_, options_.limits, index_);
  // Messages outside chunks cannot be indexed: a summary that counts messages but lists no
  // chunk describes such a file, and only a scan finds them.
  if (!summary_usable || (index_.chunks.empty() && index_.statistics.message_count > 0)) {
    scanIndex(*source_, options_.limits, index_);
  }
}

const McapChannel* McapReader::channelByTopic(const std::string& topic) const {
  for (const auto& [id, channel] : index_.channels) {
    if (channel.topic == topic) return &channel;
  }
  return nullptr;
}

const McapSchema* McapReader::schemaOf(const McapChannel& channel) const {
  const auto it = index_.schemas.find(channel.schema_id);
  return it == index_.schemas.end() ? nullptr : &it->second;
}

std::vector<McapMetadata> McapReader::readMetadata(std::vector<McapProblem>* problems) const {
  std::vector<McapMetadata> result;
  std::vector<std::uint8_t> bytes;
  for (const McapMetadataIndex& entry : index_.metadata) {
    source_->read(entry.offset, entry.length, bytes);
    RecordFrame frame;
    std::string why;
    McapMetadata metadata;
    if (bytes.size() == entry.length &&
        parseRecordFrame(bytes.data(), 0, bytes.size(), frame, why) &&
        frame.opcode == static_cast<std::uint8_t>(McapOpcode::kMetadata) &&
        parseMetadata(ByteCursor(bytes.data() + frame.content_offset, frame.content_length),
                      metadata, why)) {
      result.push_back(std::move(metadata));
    } else if (problems != nullptr) {
      problems->push_back({entry.offset, "metadata '" + excerpt(entry.name) + "' is unreadable" +
                                             (why.empty() ? "" : ": " + why)});
    }
  }
  return result;
}

McapReadReport McapReader::readMessages(
    const McapReadOptions& options,
    const std::function<bool(const McapMessageView&)>& on_message) const {
  McapReadReport report;
  std::set<std::uint16_t> wanted;
  for (const std::string& topic : options.topics) {
    for (const auto& [id, channel] : index_.channels) {
      if (channel.topic == topic) wanted.insert(id);
    }
  }
  const std::set<std::uint16_t>* wanted_ptr = options.topics.empty() ? nullptr : &wanted;

  std::vector<Source> sources;
  for (const McapChunkIndex& chunk : index_.chunks) {
    if (chunk.message_end_time_ns < options.start_ns ||
        chunk.message_start_time_ns > options.end_ns) {
      continue;
    }
    if (wanted_ptr != nullptr && !chunk.message_index_offsets.empty() &&
        std::none_of(wanted.begin(), wanted.end(), [&](std::uint16_t id) {
          return chunk.message_index_offsets.count(id) > 0;
        })) {
      continue;  // the message indexes say the chunk holds none of the wanted channels
    }
    if (wanted_ptr != nullptr && chunk.scanned_channels &&
        std::none_of(wanted.begin(), wanted.end(), [&](std::uint16_t id) {
          return chunk.scanned_channels->count(id) > 0;
        })) {
      continue;  // the scan saw none of the wanted channels in it: no second decompression
    }
    sources.push_back({chunk.message_start_time_ns, chunk.chunk_start_offset, &chunk, nullptr});
  }
  for (const McapLooseMessage& loose : index_.loose_messages) {
    sources.push_back({loose.header.log_time_ns, loose.offset, nullptr, &loose});
  }
  std::sort(sources.begin(), sources.end(), [](const Source& a, const Source& b) {
    return a.start_ns != b.start_ns ? a.start_ns < b.start_ns : a.offset < b.offset;
  });

  Merger merger(options, wanted_ptr, report);
  std::size_t next = 0;
  while (true) {
    // A source can only hold messages at or after its start time, so it need not be read
    // before the merge reaches that time.
    while (next < sources.size() && (merger.empty() || sources[next].start_ns <= merger.nextTime())) {
      const Source& source = sources[next++];
      auto bytes = std::make_shared<std::vector<std::uint8_t>>();
      if (source.chunk != nullptr) {
        McapChunkHeader header;
        McapProblem problem;
        if (!readChunkRecords(*source_, source.chunk->chunk_start_offset,
                              source.chunk->chunk_length, options_.limits, *bytes, header,
                              problem)) {
          report.problems.push_back(problem);
          continue;
        }
        ++report.chunks_read;
      } else {
        const std::uint64_t length = kRecordPrefixBytes + source.loose->content_length;
        source_->read(source.loose->offset, length, *bytes);
        if (bytes->size() != length) {
          report.problems.push_back({source.loose->offset, "message cut short; skipped"});
          continue;
        }
      }
      merger.addRecords(std::move(bytes), source.offset, index_);
    }
    if (merger.empty()) break;
    const Pending p = merger.pop();
    McapMessageView view;
    view.channel = &index_.channels.at(p.header.channel_id);
    view.header = p.header;
    view.data = p.bytes->data() + p.payload_offset;
    view.size = p.payload_size;
    view.source_offset = p.source_offset;
    ++report.messages;
    if (!on_message(view)) {
      report.stopped = true;
      break;
    }
  }
  return report;
}

}  // namespace tankside::core::log
