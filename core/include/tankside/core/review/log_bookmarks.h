#pragma once
// The bookmarks a mission log carries itself: the /station/bookmark records
// (mission_topics.h, tankside.Bookmark of operator.proto) that the station wrote while the
// mission was recorded. The station shows them on the timeline beside those of the sidecar
// (bookmark_file.h); the log is only read.

#include <string>
#include <vector>

#include "tankside/core/review/bookmark_file.h"

namespace tankside::core {

struct LogBookmarksResult {
  std::vector<Bookmark> bookmarks;   // sorted by time, t_s on the log's clock
  std::vector<std::string> problems;  // records that could not be read, and why ("PATH: ...")
};

// Never throws: a file that cannot be opened is one problem and no bookmarks; a .rblog text
// log has none. Reads only the chunks that hold the bookmark channel.
LogBookmarksResult readLogBookmarks(const std::string& log_path);

}  // namespace tankside::core
