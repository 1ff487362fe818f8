#include <algorithm>

#include <gtest/gtest.h>

#include "mcap_test_support.h"
#include "tankside/core/log/mcap_reader.h"

namespace tankside::core::log {
namespace {

using testing::TempDir;
using testing::WrittenMessage;
using testing::writeSyntheticLog;

struct ReadMessage {
  std::string topic;
  std::uint32_t sequence;
  std::uint64_t log_time_ns;
  std::uint64_t publish_time_ns;
  std::string data;
};

std::vector<ReadMessage> readAllMessages(const McapReader& reader, McapReadOptions options = {},
                                         McapReadReport* report = nullptr) {
  std::vector<ReadMessage> out;
  const McapReadReport r = reader.readMessages(options, [&](const McapMessageView& m) {
    out.push_back({m.channel->topic, m.header.sequence, m.header.log_time_ns,
                   m.header.publish_time_ns,
                   std::string(reinterpret_cast<const char*>(m.data), m.size)});
    return true;
  });
  if (report != nullptr) *report = r;
  return out;
}

void expectSame(const std::vector<WrittenMessage>& written, const std::vector<ReadMessage>& read) {
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].topic, written[i].topic) << i;
    EXPECT_EQ(read[i].sequence, written[i].sequence) << i;
    EXPECT_EQ(read[i].log_time_ns, written[i].log_time_ns) << i;
    EXPECT_EQ(read[i].publish_time_ns, written[i].publish_time_ns) << i;
    EXPECT_EQ(read[i].data, written[i].data) << i;
  }
}

class McapCompressionKinds : public ::testing::TestWithParam<McapCompression> {};

TEST_P(McapCompressionKinds, EveryMessageReadsBackExactlyInOrder) {
  TempDir dir;
  McapWriterOptions options;
  options.compression = GetParam();
  options.chunk_size_bytes = 8 * 1024;  // many chunks
  const auto written = writeSyntheticLog(dir.file("log.mcap"), options, 2000);
  const McapReader reader = McapReader::open(dir.file("log.mcap"));
  EXPECT_TRUE(reader.hasSummary());
  EXPECT_TRUE(reader.problems().empty()) << reader.problems().front().toString();
  EXPECT_GT(reader.index().chunks.size(), 10u);
  for (const McapChunkIndex& c : reader.index().chunks) {
    EXPECT_EQ(c.compression, compressionName(GetParam()));
    EXPECT_EQ(c.message_index_offsets.size(), 3u);
  }
  McapReadReport report;
  expectSame(written, readAllMessages(reader, {}, &report));
  EXPECT_TRUE(report.problems.empty());
}

INSTANTIATE_TEST_SUITE_P(All, McapCompressionKinds,
                         ::testing::Values(McapCompression::kNone, McapCompression::kLz4,
                                           McapCompression::kZstd),
                         [](const auto& param_info) {
                           return std::string(param_info.param == McapCompression::kNone  ? "none"
                                              : param_info.param == McapCompression::kLz4 ? "lz4"
                                                                                    : "zstd");
                         });

TEST(McapReader, SummaryStatisticsDescribeTheFile) {
  TempDir dir;
  const auto written = writeSyntheticLog(dir.file("log.mcap"), {}, 301);
  const McapReader reader = McapReader::open(dir.file("log.mcap"));
  const McapStatistics& s = reader.statistics();
  EXPECT_EQ(s.message_count, 301u);
  EXPECT_EQ(s.channel_count, 3u);
  EXPECT_EQ(s.schema_count, 1u);
  EXPECT_EQ(s.metadata_count, 1u);
  EXPECT_EQ(s.message_start_time_ns, written.front().log_time_ns);
  EXPECT_EQ(s.message_end_time_ns, written.back().log_time_ns);
  EXPECT_EQ(s.channel_message_counts.at(reader.channelByTopic("/a")->id), 101u);
  EXPECT_EQ(s.channel_message_counts.at(reader.channelByTopic("/c")->id), 100u);
  const auto metadata = reader.readMetadata();
  ASSERT_EQ(metadata.size(), 1u);
  EXPECT_EQ(metadata[0].name, "mission");
  EXPECT_EQ(metadata[0].metadata.at("vehicle"), "test tank");
}

TEST(McapReader, SeekReadsOnlyTheChunksThatHoldTheTime) {
  TempDir dir;
  McapWriterOptions options;
  options.chunk_size_bytes = 4 * 1024;
  const auto written = writeSyntheticLog(dir.file("log.mcap"), options, 3000);
  const McapReader reader = McapReader::open(dir.file("log.mcap"));
  ASSERT_GT(reader.index().chunks.size(), 50u);
  McapReadOptions seek;
  seek.start_ns = written[2000].log_time_ns;
  std::vector<std::uint64_t> times;
  const McapReadReport report = reader.readMessages(seek, [&](const McapMessageView& m) {
    times.push_back(m.header.log_time_ns);
    return times.size() < 5;
  });
  EXPECT_TRUE(report.stopped);
  EXPECT_LE(report.chunks_read, 2u);
  ASSERT_EQ(times.size(), 5u);
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_EQ(times[i], written[2000 + i].log_time_ns);
}

TEST(McapReader, TimeRangeIsInclusiveAtBothEnds) {
  TempDir dir;
  const auto written = writeSyntheticLog(dir.file("log.mcap"), {}, 500);
  const McapReader reader = McapReader::open(dir.file("log.mcap"));
  McapReadOptions range;
  range.start_ns = written[100].log_time_ns;
  range.end_ns = written[199].log_time_ns;
  const auto read = readAllMessages(reader, range);
  expectSame({written.begin() + 100, written.begin() + 200}, read);
}

TEST(McapReader, ChannelSubsetSkipsChunksWithoutTheChannel) {
  TempDir dir;
  {
    McapWriterOptions options;
    options.chunk_size_bytes = 1024;
    McapWriter writer(dir.file("log.mcap"), options);
    const std::uint16_t a = writer.addChannel("/a", "raw", 0);
    const std::uint16_t b = writer.addChannel("/b", "raw", 0);
    const std::string blob(600, 'x');
    // /b only in the last two chunks' worth of messages.
    for (int i = 0; i < 40; ++i) {
      writer.writeMessage(i < 36 ? a : b, 0, 1000u + static_cast<std::uint64_t>(i), 0,
                          blob.data(), blob.size());
    }
  }
  const McapReader reader = McapReader::open(dir.file("log.mcap"));
  McapReadOptions only_b;
  only_b.topics = {"/b"};
  McapReadReport report;
  const auto read = readAllMessages(reader, only_b, &report);
  ASSERT_EQ(read.size(), 4u);
  for (const auto& m : read) EXPECT_EQ(m.topic, "/b");
  EXPECT_LE(report.chunks_read, 3u);
  EXPECT_GT(reader.index().chunks.size(), 10u);
}

TEST(McapReader, MergesOutOfOrderChunksInLogTimeOrder) {
  TempDir dir;
  {
    McapWriterOptions options;
    options.chunk_size_bytes = 256;
    McapWriter writer(dir.file("log.mcap"), options);
    const std::uint16_t slow = writer.addChannel("/slow", "raw", 0);
    const std::uint16_t fast = writer.addChannel("/fast", "raw", 0);
    const std::string blob(100, 'y');
    // The slow stream arrives late: its stamps lag those written around it.
    for (std::uint64_t i = 0; i < 50; ++i) {
      writer.writeMessage(fast, 0, 100 * i, 0, blob.data(), blob.size());
      writer.writeMessage(slow, 0, i >= 3 ? 100 * (i - 3) + 50 : 50, 0, blob.data(), blob.size());
    }
  }
  const McapReader reader = McapReader::open(dir.file("log.mcap"));
  const auto read = readAllMessages(reader);
  ASSERT_EQ(read.size(), 100u);
  EXPECT_TRUE(std::is_sorted(read.begin(), read.end(), [](const auto& x, const auto& y) {
    return x.log_time_ns < y.log_time_ns;
  }));
}

TEST(McapReader, WithoutSummaryScansAndReadsTheSame) {
  TempDir dir;
  McapWriterOptions options;
  options.write_summary = false;
  options.chunk_size_bytes = 8 * 1024;
  const auto written = writeSyntheticLog(dir.file("log.mcap"), options, 1000);
  const McapReader reader = McapReader::open(dir.file("log.mcap"));
  EXPECT_FALSE(reader.hasSummary());
  EXPECT_TRUE(reader.index().scanned);
  EXPECT_TRUE(reader.index().data_end_found);
  ASSERT_TRUE(reader.index().data_crc_ok.has_value());
  EXPECT_TRUE(*reader.index().data_crc_ok);
  EXPECT_EQ(reader.statistics().message_count, 1000u);
  EXPECT_EQ(reader.readMetadata().size(), 1u);
  expectSame(written, readAllMessages(reader));
  McapReadOptions range;
  range.start_ns = written[500].log_time_ns;
  range.end_ns = written[509].log_time_ns;
  range.topics = {"/b"};
  const auto subset = readAllMessages(reader, range);
  ASSERT_EQ(subset.size(), 3u);
  EXPECT_EQ(subset[0].log_time_ns, written[502].log_time_ns);
}

TEST(McapReader, ForcedScanAgreesWithTheSummary) {
  TempDir dir;
  writeSyntheticLog(dir.file("log.mcap"), {}, 777);
  const McapReader indexed = McapReader::open(dir.file("log.mcap"));
  McapReaderOptions scan;
  scan.force_scan = true;
  const McapReader scanned = McapReader::open(dir.file("log.mcap"), scan);
  EXPECT_EQ(scanned.statistics().message_count, indexed.statistics().message_count);
  EXPECT_EQ(scanned.statistics().channel_message_counts,
            indexed.statistics().channel_message_counts);
  ASSERT_EQ(scanned.index().chunks.size(), indexed.index().chunks.size());
  for (std::size_t i = 0; i < scanned.index().chunks.size(); ++i) {
    EXPECT_EQ(scanned.index().chunks[i].chunk_start_offset,
              indexed.index().chunks[i].chunk_start_offset);
    EXPECT_EQ(scanned.index().chunks[i].message_index_offsets,
              indexed.index().chunks[i].message_index_offsets);
  }
  EXPECT_TRUE(scanned.problems().empty());
}

TEST(McapReader, RefusesAFileThatIsNotMcap) {
  TempDir dir;
  testing::writeAll(dir.file("x.mcap"), {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'});
  EXPECT_THROW(McapReader::open(dir.file("x.mcap")), std::runtime_error);
  EXPECT_THROW(McapReader::open(dir.file("missing.mcap")), std::runtime_error);
}

TEST(McapWriter, RefusesUnknownChannelsAndBadOptions) {
  TempDir dir;
  McapWriter writer(dir.file("log.mcap"), {});
  EXPECT_THROW(writer.writeMessage(7, 0, 0, 0, nullptr, 0), std::invalid_argument);
  EXPECT_THROW(writer.addChannel("/x", "raw", 9), std::invalid_argument);
  McapWriterOptions bad;
  bad.chunk_size_bytes = 0;
  EXPECT_THROW(McapWriter(dir.file("bad.mcap"), bad), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core::log
