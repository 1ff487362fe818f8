// Damaged files: cut short, bit flips, garbage. The reader must never crash, must name the
// offset of what it skipped, and must still deliver everything it could read.
#include <random>

#include <gtest/gtest.h>

#include "mcap_test_support.h"
#include "tankside/core/log/mcap_reader.h"

namespace tankside::core::log {
namespace {

using testing::TempDir;

std::uint64_t countAll(const McapReader& reader, McapReadReport* report = nullptr,
                       std::vector<std::uint64_t>* times = nullptr) {
  std::uint64_t n = 0;
  const McapReadReport r = reader.readMessages({}, [&](const McapMessageView& m) {
    if (times != nullptr) times->push_back(m.header.log_time_ns);
    ++n;
    return true;
  });
  if (report != nullptr) *report = r;
  return n;
}

McapReader fromBytes(const std::vector<std::uint8_t>& bytes, McapReaderOptions options = {}) {
  return McapReader(std::make_unique<MemoryByteSource>(bytes.data(), bytes.size()), options);
}

TEST(McapDamage, TruncatedAtManyCutPointsKeepsEveryWholeChunk) {
  TempDir dir;
  McapWriterOptions options;
  options.compression = McapCompression::kZstd;
  options.chunk_size_bytes = 2048;
  const auto written = testing::writeSyntheticLog(dir.file("log.mcap"), options, 400);
  const std::vector<std::uint8_t> full = testing::readAll(dir.file("log.mcap"));
  const McapReader intact = fromBytes(full);
  ASSERT_TRUE(intact.problems().empty());

  int cuts = 0;
  for (std::size_t cut = 0; cut < full.size(); cut += (cut < 200 ? 1 : 97)) {
    const std::vector<std::uint8_t> part(full.begin(), full.begin() + static_cast<long>(cut));
    if (cut < kMcapMagic.size()) {
      EXPECT_THROW(fromBytes(part), std::runtime_error) << cut;
      continue;
    }
    ++cuts;
    const McapReader reader = fromBytes(part);
    EXPECT_FALSE(reader.hasSummary()) << cut;
    ASSERT_FALSE(reader.problems().empty()) << "cut at " << cut;
    for (const McapProblem& p : reader.problems()) EXPECT_LE(p.offset, cut) << p.toString();

    std::uint64_t whole_chunk_messages = 0;
    for (const McapChunkIndex& c : intact.index().chunks) {
      if (c.chunk_start_offset + c.chunk_length <= cut) {
        McapReadOptions one;
        one.start_ns = c.message_start_time_ns;
        one.end_ns = c.message_end_time_ns;
        // Messages are written in time order, so a chunk's time span is its own.
        intact.readMessages(one, [&](const McapMessageView&) {
          ++whole_chunk_messages;
          return true;
        });
      }
    }
    std::vector<std::uint64_t> times;
    const std::uint64_t n = countAll(reader, nullptr, &times);
    EXPECT_GE(n, whole_chunk_messages) << "cut at " << cut;
    ASSERT_LE(n, written.size());
    for (std::size_t i = 0; i < times.size(); ++i) ASSERT_EQ(times[i], written[i].log_time_ns);
  }
  EXPECT_GT(cuts, 200);
}

TEST(McapDamage, CorruptChunkIsDetectedByItsCrcAndSkipped) {
  TempDir dir;
  McapWriterOptions options;
  options.compression = McapCompression::kNone;  // so the flipped byte is payload, not codec data
  options.chunk_size_bytes = 2048;
  const auto written = testing::writeSyntheticLog(dir.file("log.mcap"), options, 300);
  std::vector<std::uint8_t> bytes = testing::readAll(dir.file("log.mcap"));
  const McapReader intact = fromBytes(bytes);
  ASSERT_GT(intact.index().chunks.size(), 4u);
  const McapChunkIndex victim = intact.index().chunks[2];
  std::uint64_t in_victim = 0;
  McapReadOptions one;
  one.start_ns = victim.message_start_time_ns;
  one.end_ns = victim.message_end_time_ns;
  intact.readMessages(one, [&](const McapMessageView&) { return ++in_victim > 0; });
  bytes[victim.chunk_start_offset + victim.chunk_length - 10] ^= 0x40;

  const McapReader reader = fromBytes(bytes);
  EXPECT_TRUE(reader.hasSummary());
  McapReadReport report;
  const std::uint64_t n = countAll(reader, &report);
  ASSERT_EQ(report.problems.size(), 1u);
  EXPECT_EQ(report.problems[0].offset, victim.chunk_start_offset);
  EXPECT_NE(report.problems[0].message.find("CRC"), std::string::npos)
      << report.problems[0].toString();
  EXPECT_GT(in_victim, 0u);
  EXPECT_EQ(n, written.size() - in_victim);
}

TEST(McapDamage, CorruptSummaryFallsBackToAScan) {
  TempDir dir;
  const auto written = testing::writeSyntheticLog(dir.file("log.mcap"), {}, 200);
  std::vector<std::uint8_t> bytes = testing::readAll(dir.file("log.mcap"));
  // The byte before the footer record is the last byte of the summary offset section.
  bytes[bytes.size() - kFooterAndMagicBytes - 1] ^= 0x01;
  const McapReader reader = fromBytes(bytes);
  EXPECT_FALSE(reader.hasSummary());
  ASSERT_FALSE(reader.problems().empty());
  EXPECT_NE(reader.problems()[0].message.find("summary: CRC"), std::string::npos)
      << reader.problems()[0].toString();
  EXPECT_EQ(countAll(reader), written.size());
}

TEST(McapDamage, DataSectionCrcMismatchIsReportedByTheScan) {
  TempDir dir;
  McapWriterOptions options;
  options.compression = McapCompression::kNone;
  testing::writeSyntheticLog(dir.file("log.mcap"), options, 50);
  std::vector<std::uint8_t> bytes = testing::readAll(dir.file("log.mcap"));
  // Change the header's library string: covered by the data CRC only.
  bytes[8 + 9 + 4 + 4] ^= 0x20;
  McapReaderOptions scan;
  scan.force_scan = true;
  const McapReader reader = fromBytes(bytes, scan);
  ASSERT_TRUE(reader.index().data_crc_ok.has_value());
  EXPECT_FALSE(*reader.index().data_crc_ok);
}

TEST(McapDamage, RandomMutationsNeverCrash) {
  TempDir dir;
  McapWriterOptions options;
  options.compression = McapCompression::kLz4;
  options.chunk_size_bytes = 1024;
  testing::writeSyntheticLog(dir.file("log.mcap"), options, 120);
  const std::vector<std::uint8_t> full = testing::readAll(dir.file("log.mcap"));
  std::mt19937 rng(7);
  McapReaderOptions small;
  small.limits.max_chunk_bytes = 1 << 20;
  for (int round = 0; round < 300; ++round) {
    std::vector<std::uint8_t> bytes = full;
    const int flips = 1 + static_cast<int>(rng() % 8);
    for (int f = 0; f < flips; ++f) {
      const std::size_t at = 8 + rng() % (bytes.size() - 8);
      // Length fields are the interesting targets: set whole bytes to extremes sometimes.
      bytes[at] = (rng() % 3 == 0) ? 0xFF : static_cast<std::uint8_t>(rng());
    }
    const McapReader reader = fromBytes(bytes, small);
    countAll(reader);
    reader.readMetadata();
  }
}

}  // namespace
}  // namespace tankside::core::log
