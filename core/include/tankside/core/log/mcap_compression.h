#pragma once
// Chunk compression: zstd (small files), lz4 frames (fast), or none (already-compressed
// images gain nothing). Names are the MCAP ones: "zstd", "lz4", "".

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tankside::core::log {

enum class McapCompression { kNone, kLz4, kZstd };

const char* compressionName(McapCompression compression);  // "", "lz4", "zstd"
// "none" is accepted as well as "". Nullopt for an unknown name.
std::optional<McapCompression> parseCompression(std::string_view name);

// Keeps the codec's context between chunks so that each one does not allocate afresh.
class ChunkCompressor {
 public:
  explicit ChunkCompressor(McapCompression compression, int zstd_level = 3);
  ~ChunkCompressor();
  ChunkCompressor(const ChunkCompressor&) = delete;
  ChunkCompressor& operator=(const ChunkCompressor&) = delete;

  McapCompression compression() const { return compression_; }
  // Replaces `out` with the compressed form of the input. Throws std::runtime_error naming
  // the codec's error: that is a bug or exhausted memory, not bad data.
  void compress(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>& out);

 private:
  struct Codec;
  McapCompression compression_;
  int zstd_level_;
  std::unique_ptr<Codec> codec_;
};

// The most a codec can expand its input (per byte, with a small allowance for headers): a
// zstd RLE block holds 128 KiB in 4 bytes, an lz4 sequence at most 255 bytes per byte.
inline constexpr std::uint64_t kZstdLargestRatio = 32768;
inline constexpr std::uint64_t kLz4LargestRatio = 256;

// Nullopt when `size` compressed bytes can hold `uncompressed_size`, else why not. Called
// before anything is allocated from a declared size.
std::optional<std::string> checkDeclaredSize(McapCompression kind, const std::uint8_t* data,
                                             std::size_t size, std::uint64_t uncompressed_size);

// Decompresses a chunk's records into exactly `uncompressed_size` bytes (checked first with
// checkDeclaredSize()). False with `why`
// for an unknown compression name, corrupt input or a size that does not match.
bool decompressChunk(std::string_view compression, const std::uint8_t* data, std::size_t size,
                     std::uint64_t uncompressed_size, std::vector<std::uint8_t>& out,
                     std::string& why);

}  // namespace tankside::core::log
