#include "tankside/core/review/bookmark_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

namespace tankside::core {

namespace {

constexpr const char* kFormat = "tankside-bookmarks";
constexpr int kVersion = 1;

void sortByTime(std::vector<Bookmark>& bookmarks) {
  std::stable_sort(bookmarks.begin(), bookmarks.end(),
                   [](const Bookmark& a, const Bookmark& b) { return a.t_s < b.t_s; });
}

std::vector<Bookmark> parse(const std::string& text) {
  const nlohmann::json doc = nlohmann::json::parse(text);
  if (!doc.is_object() || doc.value("format", std::string()) != kFormat) {
    throw std::runtime_error("not a bookmarks file (\"format\" is not \"" + std::string(kFormat) + "\")");
  }
  if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int>() != kVersion) {
    throw std::runtime_error("unsupported version (this station reads version " + std::to_string(kVersion) + ")");
  }
  if (!doc.contains("bookmarks") || !doc["bookmarks"].is_array()) {
    throw std::runtime_error("\"bookmarks\" is not a list");
  }
  std::vector<Bookmark> bookmarks;
  std::size_t index = 0;
  for (const auto& item : doc["bookmarks"]) {
    const std::string where = "bookmark " + std::to_string(index++);
    if (!item.is_object() || !item.contains("t_s") || !item["t_s"].is_number()) {
      throw std::runtime_error(where + ": needs a number \"t_s\"");
    }
    Bookmark b;
    b.t_s = item["t_s"].get<double>();
    if (!std::isfinite(b.t_s)) throw std::runtime_error(where + ": t_s is not finite");
    for (const char* key : {"label", "note"}) {
      if (item.contains(key) && !item[key].is_string()) {
        throw std::runtime_error(where + ": \"" + key + "\" is not text");
      }
    }
    b.label = item.value("label", std::string());
    b.note = item.value("note", std::string());
    bookmarks.push_back(std::move(b));
  }
  sortByTime(bookmarks);
  return bookmarks;
}

}  // namespace

std::string bookmarkSidecarPath(const std::string& log_path) { return log_path + ".bookmarks.json"; }

BookmarkReadResult readBookmarks(const std::string& sidecar_path) {
  BookmarkReadResult result;
  std::error_code ec;
  if (!std::filesystem::exists(sidecar_path, ec)) return result;
  result.found = true;
  std::ifstream in(sidecar_path, std::ios::binary);
  if (!in) {
    result.error = sidecar_path + ": cannot be opened";
    return result;
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    result.bookmarks = parse(text.str());
  } catch (const std::exception& e) {
    result.error = sidecar_path + ": " + e.what();
  }
  return result;
}

void writeBookmarks(const std::string& sidecar_path, std::vector<Bookmark> bookmarks) {
  sortByTime(bookmarks);
  nlohmann::json doc;
  doc["format"] = kFormat;
  doc["version"] = kVersion;
  doc["bookmarks"] = nlohmann::json::array();
  for (const Bookmark& b : bookmarks) {
    if (!std::isfinite(b.t_s)) throw std::runtime_error(sidecar_path + ": a bookmark's time is not finite");
    doc["bookmarks"].push_back({{"t_s", b.t_s}, {"label", b.label}, {"note", b.note}});
  }
  const std::string text = doc.dump(2) + "\n";

  // The temporary file sits beside the sidecar so that the rename stays on one file system.
  std::random_device entropy;
  const std::filesystem::path target(sidecar_path);
  const std::filesystem::path temporary =
      target.parent_path() / (target.filename().string() + ".tmp" + std::to_string(entropy() % 1000000));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(sidecar_path + ": cannot write beside it (" + temporary.string() + ")");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error(sidecar_path + ": error writing " + temporary.string());
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error(sidecar_path + ": cannot replace it: " + ec.message());
  }
}

void insertBookmark(std::vector<Bookmark>& bookmarks, Bookmark bookmark) {
  const auto at = std::upper_bound(bookmarks.begin(), bookmarks.end(), bookmark.t_s,
                                   [](double t, const Bookmark& b) { return t < b.t_s; });
  bookmarks.insert(at, std::move(bookmark));
}

}  // namespace tankside::core
