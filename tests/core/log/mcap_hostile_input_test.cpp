// Hand-made hostile files aimed at the length checks, and every input that fuzzing found to
// crash (tests/fuzz): each must give problems with offsets, never a crash or a huge allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "mcap_test_support.h"
#include "tankside/core/log/mcap_compression.h"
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

// A record of any opcode with `content_bytes` bytes of content (the scan does not parse the
// ones it only reads through).
void appendRawRecord(Bytes& b, std::uint8_t opcode, std::size_t content_bytes) {
  b.push_back(opcode);
  const std::size_t at = b.size();
  b.resize(at + 8 + content_bytes, 0x5a);
  putU64(b, at, content_bytes);
}

// Remembers the largest single read, to show that a record is not held whole.
class LargestReadSource : public ByteSource {
 public:
  explicit LargestReadSource(const Bytes& bytes) : memory_(bytes.data(), bytes.size()) {}
  std::uint64_t size() const override { return memory_.size(); }
  void read(std::uint64_t offset, std::uint64_t size, std::vector<std::uint8_t>& out) const override {
    *largest_ = std::max(*largest_, size);
    memory_.read(offset, size, out);
  }
  std::shared_ptr<std::uint64_t> largest() const { return largest_; }

 private:
  MemoryByteSource memory_;
  std::shared_ptr<std::uint64_t> largest_ = std::make_shared<std::uint64_t>(0);
};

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

namespace tankside::core::log {
namespace {

// Counts the bytes read through it, to see which chunks a read touches.
class CountingSource : public ByteSource {
 public:
  CountingSource(const Bytes& bytes, std::uint64_t& counter) : inner_(bytes.data(), bytes.size()), counter_(counter) {}
  std::uint64_t size() const override { return inner_.size(); }
  void read(std::uint64_t offset, std::uint64_t size, std::vector<std::uint8_t>& out) const override {
    inner_.read(offset, size, out);
    counter_ += out.size();
  }

 private:
  MemoryByteSource inner_;
  std::uint64_t& counter_;
};

Bytes zstdChunkOfZeros(std::size_t zeros, std::uint64_t declared) {
  std::vector<std::uint8_t> compressed;
  ChunkCompressor compressor(McapCompression::kZstd);
  const std::vector<std::uint8_t> plain(zeros, 0);
  compressor.compress(plain.data(), plain.size(), compressed);
  Bytes b = startFile();
  McapChunkHeader header;
  header.uncompressed_size = declared;
  header.compression = "zstd";
  appendChunk(b, header, compressed.data(), compressed.size());
  return b;
}

TEST(McapHostileInput, ChunkOfZerosBeyondTheStatedLimitIsRefusedWithTheLimit) {
  // 100 MiB of zeros compress to a few kilobytes; the default limit is 64 MiB.
  const std::uint64_t zeros = 100ull << 20;
  Bytes b = zstdChunkOfZeros(zeros, zeros);
  appendDataEnd(b, 0);
  EXPECT_LT(b.size(), 20000u);
  const McapReader reader(std::make_unique<MemoryByteSource>(b.data(), b.size()));
  const McapProblem* p = find(reader.problems(), "more than the limit of 67108864");
  ASSERT_NE(p, nullptr) << (reader.problems().empty() ? "" : reader.problems().front().toString());
  EXPECT_GT(p->offset, 8u);  // the chunk's, after the magic and the header
}

TEST(McapHostileInput, DeclaredSizeIsCheckedAgainstTheCompressedBytesBeforeAllocating) {
  // An lz4 chunk cannot expand 100 bytes to 60 MB, a one-frame zstd chunk must agree with its
  // frame's own size: both are refused before a byte is allocated from the header.
  Bytes b = startFile();
  McapChunkHeader lz4;
  lz4.uncompressed_size = 60ull << 20;
  lz4.compression = "lz4";
  const std::string hundred(100, 'x');
  appendChunk(b, lz4, hundred.data(), hundred.size());
  appendDataEnd(b, 0);
  McapReader reader(std::make_unique<MemoryByteSource>(b.data(), b.size()));
  EXPECT_NE(find(reader.problems(), "more than lz4 can expand it to"), nullptr)
      << (reader.problems().empty() ? "" : reader.problems().front().toString());

  Bytes z = zstdChunkOfZeros(1000, 50ull << 20);
  appendDataEnd(z, 0);
  McapReader liar(std::make_unique<MemoryByteSource>(z.data(), z.size()));
  EXPECT_NE(find(liar.problems(), "more than zstd can expand it to"), nullptr)
      << (liar.problems().back().toString());
  // Within what zstd could expand, but not what its frame says it holds.
  Bytes frame = zstdChunkOfZeros(1000, 200'000);
  appendDataEnd(frame, 0);
  McapReader mismatch(std::make_unique<MemoryByteSource>(frame.data(), frame.size()));
  EXPECT_NE(find(mismatch.problems(), "zstd frame declares 1000 bytes, the chunk header 200000"), nullptr)
      << (mismatch.problems().back().toString());
}

TEST(McapHostileInput, AScannedChunkIsNotDecompressedAgainForATopicItDoesNotHold) {
  // Chunks without message indexes and no summary, as a killed writer or a writer that skips
  // them leaves: only the scan can know which channels each chunk holds.
  Bytes b = startFile();
  const std::string payload(200'000, 'p');
  for (int chunk = 0; chunk < 4; ++chunk) {
    Bytes records;
    appendChannel(records, {1, 0, "/big", "raw", {}});
    for (int i = 0; i < 5; ++i) {
      const std::uint64_t t = 1000 + static_cast<std::uint64_t>(10 * chunk + i);
      appendMessage(records, {1, 0, t, t}, payload.data(), payload.size());
    }
    McapChunkHeader header;
    header.message_start_time_ns = 1000 + static_cast<std::uint64_t>(10 * chunk);
    header.message_end_time_ns = header.message_start_time_ns + 4;
    header.uncompressed_size = records.size();
    appendChunk(b, header, records.data(), records.size());
  }
  Bytes small;
  appendChannel(small, {2, 0, "/small", "raw", {}});
  appendMessage(small, {2, 0, 5000, 5000}, "s", 1);
  McapChunkHeader small_header;
  small_header.message_start_time_ns = small_header.message_end_time_ns = 5000;
  small_header.uncompressed_size = small.size();
  appendChunk(b, small_header, small.data(), small.size());
  appendDataEnd(b, 0);

  std::uint64_t read_bytes = 0;
  const McapReader reader(std::make_unique<CountingSource>(b, read_bytes));
  ASSERT_TRUE(reader.index().scanned);
  ASSERT_EQ(reader.index().chunks.size(), 5u);
  const std::uint64_t after_scan = read_bytes;
  EXPECT_GT(after_scan, 4u * 1'000'000);  // the scan read every chunk once
  std::uint64_t messages = 0;
  McapReadOptions only_small;
  only_small.topics = {"/small"};
  reader.readMessages(only_small, [&](const McapMessageView&) { return ++messages > 0; });
  EXPECT_EQ(messages, 1u);
  // Only the small chunk is read again: none of the four 1 MB chunks of /big.
  EXPECT_LT(read_bytes - after_scan, 10'000u);
}

TEST(McapHostileInput, AnAttachmentIsReadThroughInPiecesNotHeldWhole) {
  // 3 MiB of attachment between a channel and its message, in a file without a summary: the
  // scan counts it, checks the data CRC through it and reads the message after it, never
  // reading more than a piece at a time.
  Bytes b = startFile();
  appendChannel(b, {1, 0, "/x", "raw", {}});
  appendRawRecord(b, static_cast<std::uint8_t>(McapOpcode::kAttachment), 3u << 20);
  appendMessage(b, {1, 0, 10, 10}, "m", 1);
  appendDataEnd(b, 0);
  LargestReadSource source(b);
  const std::shared_ptr<std::uint64_t> largest = source.largest();
  McapReaderOptions options;
  options.limits.max_chunk_bytes = 1 << 20;
  const McapReader reader(std::make_unique<LargestReadSource>(source), options);
  EXPECT_EQ(reader.statistics().attachment_count, 1u);
  std::uint64_t messages = 0;
  reader.readMessages({}, [&](const McapMessageView&) { return ++messages, true; });
  EXPECT_EQ(messages, 1u);
  EXPECT_LE(*largest, 1u << 20);
  EXPECT_EQ(find(reader.problems(), "attachment"), nullptr)
      << (reader.problems().empty() ? "" : reader.problems().front().toString());
}

TEST(McapHostileInput, ARecordBeyondTheLimitIsSkippedWithItsSizeAndTheRestRead) {
  Bytes b = startFile();
  appendChannel(b, {1, 0, "/x", "raw", {}});
  const std::size_t at = b.size();
  const std::string big((1u << 20) + (64u << 10) + 100, 'b');
  appendMessage(b, {1, 0, 10, 10}, big.data(), big.size());
  appendMessage(b, {1, 1, 20, 20}, "m", 1);
  appendDataEnd(b, 0);
  const Outcome o = readEverything(b);
  const McapProblem* p = find(o.problems, "message record of 1114234 bytes is beyond the limit of 1114112");
  ASSERT_NE(p, nullptr) << (o.problems.empty() ? "" : o.problems.front().toString());
  EXPECT_EQ(p->offset, at);
  EXPECT_EQ(o.messages, 1u);
}

TEST(McapHostileInput, ASummaryBeyondTheLimitIsNotReadButTheFileScanned) {
  // A footer whose summary starts at the first record claims the whole file as its summary.
  Bytes b = startFile();
  appendChannel(b, {1, 0, "/x", "raw", {}});
  appendMessage(b, {1, 0, 10, 10}, "m", 1);
  appendRawRecord(b, static_cast<std::uint8_t>(McapOpcode::kAttachment), 3u << 20);
  appendDataEnd(b, 0);
  McapFooter footer;
  footer.summary_start = 8;
  appendFooter(b, footer);
  appendMagic(b);
  LargestReadSource source(b);
  const std::shared_ptr<std::uint64_t> largest = source.largest();
  McapReaderOptions options;
  options.limits.max_chunk_bytes = 1 << 20;
  const McapReader reader(std::make_unique<LargestReadSource>(source), options);
  EXPECT_NE(find(reader.problems(), "is beyond the limit of 1114112; scanning the file instead"), nullptr)
      << (reader.problems().empty() ? "" : reader.problems().front().toString());
  std::uint64_t messages = 0;
  reader.readMessages({}, [&](const McapMessageView&) { return ++messages, true; });
  EXPECT_EQ(messages, 1u);
  EXPECT_LE(*largest, 1u << 20);
}

TEST(McapHostileInput, AChunkIndexPointingAtAChunkBeyondTheLimitIsNotReadWhole) {
  // A well-formed log whose one chunk holds 2 MiB, read with a limit of 1 MiB: through its
  // summary, the chunk is refused by its length before it is read.
  testing::TempDir dir;
  McapWriterOptions writer_options;
  writer_options.compression = McapCompression::kNone;
  writer_options.chunk_size_bytes = 4u << 20;
  {
    McapWriter writer(dir.file("big.mcap"), writer_options);
    const std::uint16_t schema = writer.addSchema("test.Blob", "", "");
    const std::uint16_t channel = writer.addChannel("/big", "raw", schema);
    const std::string payload(2u << 20, 'q');
    writer.writeMessage(channel, 0, 10, 10, payload.data(), payload.size());
    writer.close();
  }
  const Bytes b = testing::readAll(dir.file("big.mcap"));
  LargestReadSource source(b);
  const std::shared_ptr<std::uint64_t> largest = source.largest();
  McapReaderOptions options;
  options.limits.max_chunk_bytes = 1 << 20;
  const McapReader reader(std::make_unique<LargestReadSource>(source), options);
  ASSERT_TRUE(reader.hasSummary());
  const McapReadReport report = reader.readMessages({}, [](const McapMessageView&) { return true; });
  EXPECT_NE(find(report.problems, "bytes is beyond the limit of 1114112; skipped"), nullptr)
      << (report.problems.empty() ? "" : report.problems.front().toString());
  EXPECT_LE(*largest, 1114112u);
}

}  // namespace
}  // namespace tankside::core::log
