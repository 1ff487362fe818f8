// Hand-made hostile files aimed at the length checks, and every input that fuzzing found to
// crash (tests/fuzz): each must give problems with offsets, never a crash or a huge allocation.
#include <gtest/gtest.h>

#include "mcap_test_support.h"
#include "tankside/core/log/mcap_record_encoder.h"
#include "tankside/core/log/mcap_reader.h"

namespace tankside::core::log {
namespace {

void putU64(Bytes& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

Bytes startFile() {
  Bytes b;
  appendMagic(b);
  appendHeader(b, {"", "hostile"});
  return b;
}

struct Outcome {
  std::uint64_t messages = 0;
  std::vector<McapProblem> problems;
};

// The problem whose message contains `text`, or null.
const McapProblem* find(const std::vector<McapProblem>& problems, const std::string& text) {
  for (const McapProblem& p : problems) {
    if (p.message.find(text) != std::string::npos) return &p;
  }
  return nullptr;
}

Outcome readEverything(const Bytes& bytes) {
  McapReaderOptions options;
  options.limits.max_chunk_bytes = 1 << 20;
  const McapReader reader(std::make_unique<MemoryByteSource>(bytes.data(), bytes.size()), options);
  Outcome outcome{0, reader.problems()};
  const McapReadReport report = reader.readMessages({}, [&](const McapMessageView&) {
    ++outcome.messages;
    return true;
  });
  outcome.problems.insert(outcome.problems.end(), report.problems.begin(), report.problems.end());
  reader.readMetadata(&outcome.problems);
  return outcome;
}

TEST(McapHostileInput, RecordLengthOfAllOnesIsReportedAtItsOffset) {
  Bytes b = startFile();
  const std::size_t at = b.size();
  appendChannel(b, {1, 0, "/x", "raw", {}});
  putU64(b, at + 1, UINT64_MAX);
  const Outcome o = readEverything(b);
  const McapProblem* p = find(o.problems, "runs past the end");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->offset, at);
}

TEST(McapHostileInput, ChunkClaimingAHugeUncompressedSizeIsSkippedNotAllocated) {
  Bytes b = startFile();
  const std::size_t at = b.size();
  const std::string records = "abc";
  McapChunkHeader header;
  header.uncompressed_size = 1ull << 62;
  header.compression = "zstd";
  appendChunk(b, header, records.data(), records.size());
  appendDataEnd(b, 0);
  const Outcome o = readEverything(b);
  const McapProblem* p = find(o.problems, "more than the limit");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->offset, at);
}

TEST(McapHostileInput, StringAndMapLengthsBeyondTheRecordAreRefused) {
  Bytes b = startFile();
  const std::size_t at = b.size();
  appendChannel(b, {1, 0, "/topic", "raw", {{"k", "v"}}});
  // The topic's uint32 length, after opcode(1) + length(8) + id(2) + schema id(2).
  b[at + 13] = 0xFF;
  b[at + 14] = 0xFF;
  b[at + 15] = 0xFF;
  b[at + 16] = 0x7F;
  appendDataEnd(b, 0);
  const Outcome o = readEverything(b);
  const McapProblem* p = find(o.problems, "string of");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->offset, at);
}

TEST(McapHostileInput, FooterPointingOutsideTheFileFallsBackToAScan) {
  testing::TempDir dir;
  testing::writeSyntheticLog(dir.file("log.mcap"), {}, 30);
  Bytes b = testing::readAll(dir.file("log.mcap"));
  const std::size_t footer = b.size() - kFooterAndMagicBytes;
  putU64(b, footer + 9, UINT64_MAX - 3);  // summary_start
  const Outcome o = readEverything(b);
  EXPECT_EQ(o.messages, 30u);
  EXPECT_NE(find(o.problems, "outside the file"), nullptr);
}

TEST(McapHostileInput, ChunkIndexPointingOutsideTheDataSectionFallsBackToAScan) {
  testing::TempDir dir;
  McapWriterOptions options;
  options.compression = McapCompression::kNone;
  testing::writeSyntheticLog(dir.file("log.mcap"), options, 30);
  Bytes b = testing::readAll(dir.file("log.mcap"));
  McapReaderOptions no_crc;
  no_crc.limits.verify_crcs = false;  // so the summary is parsed and its indexes checked
  const McapReader intact(std::make_unique<MemoryByteSource>(b.data(), b.size()));
  ASSERT_EQ(intact.index().chunks.size(), 1u);
  // Find the chunk index record in the summary by its opcode and start offset value.
  const std::uint64_t start = intact.index().chunks[0].chunk_start_offset;
  std::size_t found = 0;
  for (std::size_t i = b.size() - kFooterAndMagicBytes; i-- > 0;) {
    if (b[i] == 0x08) {
      std::uint64_t v = 0;
      for (int k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>(b[i + 9 + 16 + static_cast<std::size_t>(k)]) << (8 * k);
      if (v == start) {
        found = i;
        break;
      }
    }
  }
  ASSERT_NE(found, 0u);
  putU64(b, found + 9 + 16 + 8, UINT64_MAX);  // chunk_length
  const McapReader reader(std::make_unique<MemoryByteSource>(b.data(), b.size()), no_crc);
  EXPECT_FALSE(reader.hasSummary());
  ASSERT_FALSE(reader.problems().empty());
  EXPECT_NE(reader.problems()[0].message.find("outside the data section"), std::string::npos);
  EXPECT_EQ(reader.statistics().message_count, 30u);
}

TEST(McapHostileInput, MessageShorterThanItsHeaderIsSkipped) {
  Bytes b = startFile();
  appendChannel(b, {1, 0, "/x", "raw", {}});
  const std::size_t at = b.size();
  b.push_back(0x05);
  for (int i = 0; i < 8; ++i) b.push_back(i == 0 ? 5 : 0);  // 5 bytes of content
  for (int i = 0; i < 5; ++i) b.push_back(1);
  appendDataEnd(b, 0);
  const Outcome o = readEverything(b);
  EXPECT_EQ(o.messages, 0u);
  const McapProblem* p = find(o.problems, "bytes left");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->offset, at);
}

TEST(McapHostileInput, MessageOnAnUndefinedChannelIsSkipped) {
  Bytes b = startFile();
  const std::size_t at = b.size();
  const std::string data = "payload";
  appendMessage(b, {9, 0, 5, 5}, data.data(), data.size());
  appendDataEnd(b, 0);
  const Outcome o = readEverything(b);
  EXPECT_EQ(o.messages, 0u);
  const McapProblem* p = find(o.problems, "channel 9");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->offset, at);
}

}  // namespace
}  // namespace tankside::core::log
