#pragma once
// Bookmarks and notes a reviewer leaves on a log, kept in a sidecar file beside it
// (MISSION.mcap -> MISSION.mcap.bookmarks.json), so the log itself is never changed. The
// sidecar is rewritten whole, atomically: written to a temporary file in the same folder and
// renamed over the old one, so a crash leaves either the old bookmarks or the new ones.
//
//   {"format": "tankside-bookmarks", "version": 1,
//    "bookmarks": [{"t_s": 12.5, "label": "first corner", "note": "laser lost the left wall"}]}
//
// t_s is on the log's clock (seconds). Bookmarks are kept sorted by time.

#include <optional>
#include <string>
#include <vector>

namespace tankside::core {

struct Bookmark {
  double t_s = 0.0;
  std::string label;
  std::string note;
  bool operator==(const Bookmark&) const = default;
};

// The sidecar's path for a log.
std::string bookmarkSidecarPath(const std::string& log_path);

struct BookmarkReadResult {
  std::vector<Bookmark> bookmarks;  // sorted by time
  bool found = false;               // the sidecar exists
  std::string error;                // why it could not be read ("FILE: reason"), else empty
};

// Never throws: a missing sidecar is no bookmarks, a damaged one an error with nothing read.
BookmarkReadResult readBookmarks(const std::string& sidecar_path);

// Throws std::runtime_error naming the path when it cannot be written; the old sidecar, if
// any, is then unchanged.
void writeBookmarks(const std::string& sidecar_path, std::vector<Bookmark> bookmarks);

// Inserts keeping the order by time (after any bookmark at the same time).
void insertBookmark(std::vector<Bookmark>& bookmarks, Bookmark bookmark);

}  // namespace tankside::core
