#include "tankside/core/review/bookmark_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "test_output.h"

namespace tankside::core {
namespace {

namespace fs = std::filesystem;

fs::path freshDirectory(const std::string& name) {
  const fs::path dir = tankside::testing::testOutputDirectory() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(BookmarkFile, RoundTripBesideTheLogWhichIsNeverTouched) {
  const fs::path dir = freshDirectory("bookmarks-round-trip");
  const fs::path log = dir / "trial.mcap";
  std::ofstream(log, std::ios::binary) << "not really a log";
  const std::string sidecar = bookmarkSidecarPath(log.string());
  EXPECT_EQ(sidecar, log.string() + ".bookmarks.json");

  EXPECT_FALSE(readBookmarks(sidecar).found);
  EXPECT_TRUE(readBookmarks(sidecar).error.empty());

  std::vector<Bookmark> marks = {{12.5, "corner", "laser lost the left wall"}, {3.25, "start", ""}};
  insertBookmark(marks, {5.0, "turn \"one\"", "quotes, commas\nand a new line"});
  writeBookmarks(sidecar, marks);
  const BookmarkReadResult read = readBookmarks(sidecar);
  EXPECT_TRUE(read.found);
  EXPECT_TRUE(read.error.empty()) << read.error;
  ASSERT_EQ(read.bookmarks.size(), 3u);
  EXPECT_EQ(read.bookmarks[0], (Bookmark{3.25, "start", ""}));
  EXPECT_EQ(read.bookmarks[1], (Bookmark{5.0, "turn \"one\"", "quotes, commas\nand a new line"}));
  EXPECT_EQ(read.bookmarks[2].t_s, 12.5);
  EXPECT_EQ(slurp(log), "not really a log");

  // Rewriting replaces the file whole and leaves no temporary file behind.
  writeBookmarks(sidecar, {{1.0, "only", ""}});
  EXPECT_EQ(readBookmarks(sidecar).bookmarks.size(), 1u);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2);
}

TEST(BookmarkFile, ADamagedSidecarIsAnErrorNamingItAndNothingIsRead) {
  const fs::path dir = freshDirectory("bookmarks-damaged");
  const std::string sidecar = (dir / "x.mcap.bookmarks.json").string();
  const auto expectError = [&](const std::string& text, const std::string& reason) {
    std::ofstream(sidecar, std::ios::binary | std::ios::trunc) << text;
    const BookmarkReadResult r = readBookmarks(sidecar);
    EXPECT_TRUE(r.found);
    EXPECT_TRUE(r.bookmarks.empty());
    EXPECT_NE(r.error.find(sidecar), std::string::npos) << r.error;
    EXPECT_NE(r.error.find(reason), std::string::npos) << r.error;
  };
  expectError("{\"format\": \"tankside-bookmarks\", \"version\": 1, \"bookm", "parse");
  expectError("{\"format\": \"other\", \"version\": 1, \"bookmarks\": []}", "not a bookmarks file");
  expectError("{\"format\": \"tankside-bookmarks\", \"version\": 2, \"bookmarks\": []}", "unsupported version");
  expectError("{\"format\": \"tankside-bookmarks\", \"version\": 1, \"bookmarks\": [{\"label\": \"x\"}]}",
              "bookmark 0: needs a number \"t_s\"");
  expectError("{\"format\": \"tankside-bookmarks\", \"version\": 1, \"bookmarks\": [{\"t_s\": 1, \"note\": 5}]}",
              "\"note\" is not text");
}

TEST(BookmarkFile, AnUnwritableFolderThrowsAndKeepsTheOldSidecar) {
  EXPECT_THROW(writeBookmarks("/nonexistent-dir/x.mcap.bookmarks.json", {{1.0, "a", ""}}), std::runtime_error);
  const fs::path dir = freshDirectory("bookmarks-keep");
  const std::string sidecar = (dir / "x.mcap.bookmarks.json").string();
  writeBookmarks(sidecar, {{1.0, "kept", ""}});
  EXPECT_THROW(writeBookmarks(sidecar, {{std::nan(""), "bad", ""}}), std::runtime_error);
  ASSERT_EQ(readBookmarks(sidecar).bookmarks.size(), 1u);
  EXPECT_EQ(readBookmarks(sidecar).bookmarks[0].label, "kept");
}

}  // namespace
}  // namespace tankside::core
