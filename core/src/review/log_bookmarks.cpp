#include "tankside/core/review/log_bookmarks.h"

#include <stdexcept>

#include "tankside/core/log/event_codec.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/operator.pb.h"

namespace tankside::core {

LogBookmarksResult readLogBookmarks(const std::string& log_path) {
  LogBookmarksResult result;
  const bool mcap = log_path.size() >= 5 && log_path.compare(log_path.size() - 5, 5, ".mcap") == 0;
  if (!mcap) return result;
  try {
    const log::McapReader reader = log::McapReader::open(log_path);
    if (reader.channelByTopic(log::kBookmarkTopic) == nullptr) return result;
    log::McapReadOptions options;
    options.topics = {log::kBookmarkTopic};
    const log::McapReadReport report = reader.readMessages(options, [&](const log::McapMessageView& message) {
      tankside::Bookmark record;
      if (!record.ParseFromArray(message.data, static_cast<int>(message.size))) {
        result.problems.push_back(log_path + ": a bookmark record at offset " + std::to_string(message.source_offset) +
                                  " is not a tankside.Bookmark; skipped");
        return true;
      }
      try {
        const Stamp t = record.has_timestamp()
                            ? log::fromTimestamp(record.timestamp())
                            : Stamp::fromNanoseconds(static_cast<std::int64_t>(message.header.log_time_ns));
        insertBookmark(result.bookmarks, Bookmark{t.seconds(), record.label(), record.note()});
      } catch (const std::exception& e) {
        result.problems.push_back(log_path + ": a bookmark record at offset " + std::to_string(message.source_offset) +
                                  " has an unusable time (" + e.what() + "); skipped");
      }
      return true;
    });
    for (const log::McapProblem& p : report.problems) result.problems.push_back(log_path + ": " + p.toString());
  } catch (const std::exception& e) {
    result.problems.push_back(std::string("bookmarks in the log not read: ") + e.what());
  }
  return result;
}

}  // namespace tankside::core
