#pragma once
// Reads an MCAP file written by Tankside or by any other conforming writer.
//
// Opening reads only the summary when the file has one (instant, whatever its size); a file
// without one (a recorder that was killed, a writer that skips it) is scanned from the start.
// Messages come out merged across channels in log-time order, optionally limited to a time
// range and a set of topics; chunks outside the range or without the wanted channels are not
// read at all, so a seek costs about one chunk.
//
// Bad bytes never throw and never crash: each is a McapProblem naming its file offset, the
// affected chunk or record is skipped and everything else is still delivered.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/log/byte_source.h"
#include "tankside/core/log/mcap_file_index.h"
#include "tankside/core/log/mcap_records.h"

namespace tankside::core::log {

struct McapReaderOptions {
  McapLimits limits;
  // Ignore any summary and scan the data section (recovery, and to check a whole file).
  bool force_scan = false;
};

struct McapMessageView {
  const McapChannel* channel = nullptr;
  McapMessageHeader header;
  const std::uint8_t* data = nullptr;  // valid during the callback only
  std::size_t size = 0;
  // File offset of the chunk holding the message (or of the message record outside chunks),
  // for problem reports.
  std::uint64_t source_offset = 0;
};

struct McapReadOptions {
  std::uint64_t start_ns = 0;                     // inclusive log time
  std::uint64_t end_ns = UINT64_MAX;              // inclusive log time
  std::vector<std::string> topics;                // empty: every channel
};

struct McapReadReport {
  std::uint64_t messages = 0;
  std::uint64_t chunks_read = 0;
  bool stopped = false;  // the callback asked to stop
  std::vector<McapProblem> problems;  // what was skipped while reading
};

class McapReader {
 public:
  // Throws std::runtime_error naming the path when it cannot be opened, and when it is not
  // an MCAP file at all (no magic at its start). Everything else is a problem, not a throw.
  static McapReader open(const std::string& path, McapReaderOptions options = {});
  explicit McapReader(std::unique_ptr<ByteSource> source, McapReaderOptions options = {});

  std::uint64_t fileSize() const { return source_->size(); }
  const McapFileIndex& index() const { return index_; }
  bool hasSummary() const { return index_.has_summary; }
  const McapStatistics& statistics() const { return index_.statistics; }
  const std::vector<McapProblem>& problems() const { return index_.problems; }
  const McapChannel* channelByTopic(const std::string& topic) const;
  const McapSchema* schemaOf(const McapChannel& channel) const;

  // The metadata records, in file order. Unreadable ones are reported in `problems`.
  std::vector<McapMetadata> readMetadata(std::vector<McapProblem>* problems = nullptr) const;

  // Calls `on_message` for every selected message in log-time order (file order for equal
  // times) until it returns false.
  McapReadReport readMessages(const McapReadOptions& options,
                              const std::function<bool(const McapMessageView&)>& on_message) const;

 private:
  std::unique_ptr<ByteSource> source_;
  McapReaderOptions options_;
  McapFileIndex index_;
};

}  // namespace tankside::core::log
