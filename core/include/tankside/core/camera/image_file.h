#pragma once
// Decoding images from untrusted files and log messages with a bounded cost.
//
// A compressed image states its size in its header; a few hundred bytes can declare a
// 20000 x 20000 picture that would take gigabytes to decode. The header is therefore read
// first (PNG IHDR, JPEG start-of-frame, BMP info header, PNM header: the formats read here)
// and an image beyond ImageLimits is refused before OpenCV decodes anything. Other formats are
// refused by name. Sizes are pixels.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

namespace tankside::core {

struct ImageLimits {
  int max_side_px = 16384;
  std::uint64_t max_pixels = 1ull << 25;  // 33.5 megapixels: ~100 MB as 8-bit colour
};

struct ImageHeader {
  std::string format;  // "png", "jpeg", "bmp", "pnm"
  int width_px = 0;
  int height_px = 0;
  int channels = 0;
  int bit_depth = 0;  // per sample
};

// The header of the encoded image in `bytes`, or nullopt with `why` (unknown format, header
// cut short or inconsistent).
std::optional<ImageHeader> probeImageHeader(const std::uint8_t* bytes, std::size_t size,
                                            std::string& why);

// Nullopt when `header` is within `limits`, else the reason ("declares 20000x20000 pixels,
// more than the limit of ...").
std::optional<std::string> checkImageHeader(const ImageHeader& header, const ImageLimits& limits);

// Probes, checks and decodes (`imread_flags` as cv::imdecode takes them). An empty Mat with
// `why` when the image is refused or does not decode; never throws for bad bytes.
cv::Mat decodeImageBytes(const std::uint8_t* bytes, std::size_t size, int imread_flags,
                         const ImageLimits& limits, std::string& why);

// Reads an image file: a regular file of at most 256 MB (refused otherwise, as a FIFO or a
// device is), then as decodeImageBytes(). Throws std::runtime_error "PATH: reason".
cv::Mat readImageFile(const std::string& path, int imread_flags, const ImageLimits& limits = {});

}  // namespace tankside::core
