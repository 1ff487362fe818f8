#include "tankside/core/log/mcap_compression.h"

#include <cstring>
#include <stdexcept>

#include <lz4frame.h>
#include <zstd.h>

#include "tankside/core/model/input_file.h"

namespace tankside::core::log {

struct ChunkCompressor::Codec {
  ZSTD_CCtx* zstd = nullptr;
  LZ4F_cctx* lz4 = nullptr;
  ~Codec() {
    if (zstd != nullptr) ZSTD_freeCCtx(zstd);
    if (lz4 != nullptr) LZ4F_freeCompressionContext(lz4);
  }
};

const char* compressionName(McapCompression compression) {
  switch (compression) {
    case McapCompression::kNone: return "";
    case McapCompression::kLz4: return "lz4";
    case McapCompression::kZstd: return "zstd";
  }
  return "";
}

std::optional<McapCompression> parseCompression(std::string_view name) {
  if (name.empty() || name == "none") return McapCompression::kNone;
  if (name == "lz4") return McapCompression::kLz4;
  if (name == "zstd") return McapCompression::kZstd;
  return std::nullopt;
}

ChunkCompressor::ChunkCompressor(McapCompression compression, int zstd_level)
    : compression_(compression), zstd_level_(zstd_level), codec_(std::make_unique<Codec>()) {
  if (zstd_level < 1 || zstd_level > ZSTD_maxCLevel()) {
    throw std::invalid_argument("zstd level " + std::to_string(zstd_level) + " is not in [1, " +
                                std::to_string(ZSTD_maxCLevel()) + "]");
  }
  if (compression_ == McapCompression::kZstd) {
    codec_->zstd = ZSTD_createCCtx();
    if (codec_->zstd == nullptr) throw std::runtime_error("zstd: cannot create a context");
  } else if (compression_ == McapCompression::kLz4) {
    if (LZ4F_isError(LZ4F_createCompressionContext(&codec_->lz4, LZ4F_VERSION))) {
      throw std::runtime_error("lz4: cannot create a context");
    }
  }
}

ChunkCompressor::~ChunkCompressor() = default;

void ChunkCompressor::compress(const std::uint8_t* data, std::size_t size,
                               std::vector<std::uint8_t>& out) {
  switch (compression_) {
    case McapCompression::kNone:
      out.assign(data, data + size);
      return;
    case McapCompression::kZstd: {
      out.resize(ZSTD_compressBound(size));
      const std::size_t n =
          ZSTD_compressCCtx(codec_->zstd, out.data(), out.size(), data, size, zstd_level_);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
      out.resize(n);
      return;
    }
    case McapCompression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.blockSizeID = LZ4F_max4MB;
      prefs.frameInfo.contentSize = size;  // lets a reader check the size before decoding
      // Begin/update/end on the kept context: the one-shot call would allocate a context
      // per chunk.
      out.resize(LZ4F_HEADER_SIZE_MAX + LZ4F_compressBound(size, &prefs));
      std::size_t n = LZ4F_compressBegin(codec_->lz4, out.data(), out.size(), &prefs);
      if (!LZ4F_isError(n)) {
        const std::size_t body = LZ4F_compressUpdate(codec_->lz4, out.data() + n, out.size() - n,
                                                     data, size, nullptr);
        n = LZ4F_isError(body) ? body : n + body;
      }
      if (!LZ4F_isError(n)) {
        const std::size_t tail =
            LZ4F_compressEnd(codec_->lz4, out.data() + n, out.size() - n, nullptr);
        n = LZ4F_isError(tail) ? tail : n + tail;
      }
      if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
      out.resize(n);
      return;
    }
  }
}

std::optional<std::string> checkDeclaredSize(McapCompression kind, const std::uint8_t* data,
                                             std::size_t size, std::uint64_t uncompressed_size) {
  const auto too_large = [&](const char* codec, std::uint64_t ratio) -> std::optional<std::string> {
    const std::uint64_t most = (static_cast<std::uint64_t>(size) + 64) * ratio;
    if (uncompressed_size <= most) return std::nullopt;
    return std::string(codec) + " chunk of " + std::to_string(size) + " bytes declares " +
           std::to_string(uncompressed_size) + " uncompressed, more than " + codec +
           " can expand it to (" + std::to_string(most) + ")";
  };
  switch (kind) {
    case McapCompression::kNone:
      return std::nullopt;
    case McapCompression::kZstd: {
      if (auto refused = too_large("zstd", kZstdLargestRatio)) return refused;
      const unsigned long long declared = ZSTD_getFrameContentSize(data, size);
      if (declared == ZSTD_CONTENTSIZE_ERROR) return std::string("zstd: not a zstd frame");
      // A chunk that is one frame stating its size must agree with it; a chunk of several
      // frames (or none stated) is checked by the decoder against the buffer's end.
      const bool one_frame = ZSTD_findFrameCompressedSize(data, size) == size;
      if (declared != ZSTD_CONTENTSIZE_UNKNOWN && (declared > uncompressed_size ||
                                                   (one_frame && declared != uncompressed_size))) {
        return "zstd frame declares " + std::to_string(declared) + " bytes, the chunk header " +
               std::to_string(uncompressed_size);
      }
      return std::nullopt;
    }
    case McapCompression::kLz4:
      return too_large("lz4", kLz4LargestRatio);
  }
  return std::nullopt;
}

bool decompressChunk(std::string_view compression, const std::uint8_t* data, std::size_t size,
                     std::uint64_t uncompressed_size, std::vector<std::uint8_t>& out,
                     std::string& why) {
  const auto kind = parseCompression(compression);
  if (!kind) {
    why = "unknown compression '" + excerpt(compression) + "'";
    return false;
  }
  if (*kind == McapCompression::kNone) {
    if (size != uncompressed_size) {
      why = "uncompressed chunk holds " + std::to_string(size) + " bytes, its header says " +
            std::to_string(uncompressed_size);
      return false;
    }
    out.assign(data, data + size);
    return true;
  }
  // Nothing is allocated from the declared size before the compressed bytes are seen to be
  // able to hold it: a 30 kB chunk must not make the reader allocate a gigabyte.
  if (auto refused = checkDeclaredSize(*kind, data, size, uncompressed_size)) {
    why = *refused;
    return false;
  }
  out.resize(static_cast<std::size_t>(uncompressed_size));
  if (*kind == McapCompression::kZstd) {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
    if (ZSTD_isError(n)) {
      why = std::string("zstd: ") + ZSTD_getErrorName(n);
      return false;
    }
    if (n != uncompressed_size) {
      why = "zstd chunk decompressed to " + std::to_string(n) + " bytes, its header says " +
            std::to_string(uncompressed_size);
      return false;
    }
    return true;
  }
  LZ4F_dctx* dctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION))) {
    why = "lz4: cannot create a context";
    return false;
  }
  std::size_t produced = 0;
  std::size_t consumed = 0;
  std::size_t hint = 1;
  while (hint != 0 && consumed < size) {
    std::size_t dst_size = out.size() - produced;
    std::size_t src_size = size - consumed;
    hint = LZ4F_decompress(dctx, out.data() + produced, &dst_size, data + consumed, &src_size,
                           nullptr);
    if (LZ4F_isError(hint)) {
      why = std::string("lz4: ") + LZ4F_getErrorName(hint);
      LZ4F_freeDecompressionContext(dctx);
      return false;
    }
    produced += dst_size;
    consumed += src_size;
    // No progress with input left means the frame wants more output room than the header
    // promised: the sizes disagree.
    if (dst_size == 0 && src_size == 0) break;
  }
  LZ4F_freeDecompressionContext(dctx);
  if (hint != 0) {
    why = "lz4 frame is incomplete or larger than the " + std::to_string(uncompressed_size) +
          " bytes its header says";
    return false;
  }
  if (produced != uncompressed_size) {
    why = "lz4 chunk decompressed to " + std::to_string(produced) + " bytes, its header says " +
          std::to_string(uncompressed_size);
    return false;
  }
  return true;
}

}  // namespace tankside::core::log
