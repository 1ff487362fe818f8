#include "tankside/core/camera/image_file.h"

#include <cctype>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "tankside/core/model/input_file.h"

namespace tankside::core {

namespace {

constexpr std::uint64_t kMaxImageFileBytes = 256ull << 20;

std::uint32_t bigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}
std::uint16_t bigEndian16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
std::int32_t littleEndian32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) |
                                   (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24));
}
std::uint16_t littleEndian16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

std::optional<ImageHeader> probePng(const std::uint8_t* b, std::size_t size, std::string& why) {
  // Signature (8), then the IHDR chunk: length (4), type (4), width, height, depth, colour.
  if (size < 8 + 8 + 13 || std::string_view(reinterpret_cast<const char*>(b + 12), 4) != "IHDR") {
    why = "PNG header cut short or without its IHDR chunk";
    return std::nullopt;
  }
  ImageHeader h;
  h.format = "png";
  const std::uint32_t w = bigEndian32(b + 16);
  const std::uint32_t ht = bigEndian32(b + 20);
  if (w == 0 || ht == 0 || w > 0x7fffffffu || ht > 0x7fffffffu) {
    why = "PNG header declares " + std::to_string(w) + "x" + std::to_string(ht) + " pixels";
    return std::nullopt;
  }
  h.width_px = static_cast<int>(w);
  h.height_px = static_cast<int>(ht);
  h.bit_depth = b[24];
  switch (b[25]) {
    case 0: h.channels = 1; break;
    case 2: h.channels = 3; break;
    case 3: h.channels = 3; h.bit_depth = 8; break;  // palette, decoded as colour
    case 4: h.channels = 2; break;
    case 6: h.channels = 4; break;
    default:
      why = "PNG header has colour type " + std::to_string(b[25]) + ", which PNG does not define";
      return std::nullopt;
  }
  return h;
}

std::optional<ImageHeader> probeJpeg(const std::uint8_t* b, std::size_t size, std::string& why) {
  std::size_t pos = 2;
  while (pos + 4 <= size) {
    if (b[pos] != 0xff) {
      why = "JPEG marker expected at byte " + std::to_string(pos);
      return std::nullopt;
    }
    const std::uint8_t marker = b[pos + 1];
    if (marker == 0xff) {  // fill byte
      ++pos;
      continue;
    }
    if (marker == 0xd8 || marker == 0x01 || (marker >= 0xd0 && marker <= 0xd7)) {
      pos += 2;  // markers without a length
      continue;
    }
    const std::uint16_t length = bigEndian16(b + pos + 2);
    if (length < 2) {
      why = "JPEG segment at byte " + std::to_string(pos) + " has length " + std::to_string(length);
      return std::nullopt;
    }
    const bool start_of_frame = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 &&
                                marker != 0xc8 && marker != 0xcc;
    if (start_of_frame) {
      if (pos + 10 > size || length < 8) break;
      ImageHeader h;
      h.format = "jpeg";
      h.bit_depth = b[pos + 4];
      h.height_px = bigEndian16(b + pos + 5);
      h.width_px = bigEndian16(b + pos + 7);
      h.channels = b[pos + 9];
      if (h.width_px == 0 || h.height_px == 0 || h.channels == 0) {
        why = "JPEG frame header declares " + std::to_string(h.width_px) + "x" +
              std::to_string(h.height_px) + " pixels of " + std::to_string(h.channels) +
              " components";
        return std::nullopt;
      }
      return h;
    }
    if (marker == 0xd9 || marker == 0xda) break;  // end of image or scan before any frame
    pos += 2 + length;
  }
  why = "JPEG without a frame header (start-of-frame marker)";
  return std::nullopt;
}

std::optional<ImageHeader> probeBmp(const std::uint8_t* b, std::size_t size, std::string& why) {
  if (size < 26) {
    why = "BMP header cut short";
    return std::nullopt;
  }
  ImageHeader h;
  h.format = "bmp";
  const std::int32_t info_size = littleEndian32(b + 14);
  std::int64_t w = 0;
  std::int64_t ht = 0;
  if (info_size == 12) {
    w = littleEndian16(b + 18);
    ht = littleEndian16(b + 20);
    h.bit_depth = size >= 26 ? littleEndian16(b + 24) : 0;
  } else {
    if (size < 30) {
      why = "BMP header cut short";
      return std::nullopt;
    }
    w = littleEndian32(b + 18);
    ht = littleEndian32(b + 22);
    h.bit_depth = littleEndian16(b + 28);
  }
  if (ht < 0) ht = -ht;  // top-down rows
  if (w <= 0 || ht <= 0 || w > 0x7fffffff || ht > 0x7fffffff) {
    why = "BMP header declares " + std::to_string(w) + "x" + std::to_string(ht) + " pixels";
    return std::nullopt;
  }
  h.width_px = static_cast<int>(w);
  h.height_px = static_cast<int>(ht);
  h.channels = h.bit_depth == 32 ? 4 : 3;
  h.bit_depth = 8;
  return h;
}

std::optional<ImageHeader> probePnm(const std::uint8_t* b, std::size_t size, std::string& why) {
  std::size_t pos = 2;
  std::uint64_t numbers[2] = {0, 0};
  for (std::uint64_t& n : numbers) {
    while (pos < size && (std::isspace(b[pos]) || b[pos] == '#')) {
      if (b[pos] == '#') {
        while (pos < size && b[pos] != '\n') ++pos;
      } else {
        ++pos;
      }
    }
    std::size_t digits = 0;
    while (pos < size && std::isdigit(b[pos]) && digits < 11) {
      n = n * 10 + static_cast<std::uint64_t>(b[pos] - '0');
      ++pos;
      ++digits;
    }
    if (digits == 0 || digits == 11) {
      why = "PNM header: width and height expected";
      return std::nullopt;
    }
  }
  if (numbers[0] == 0 || numbers[1] == 0 || numbers[0] > 0x7fffffff || numbers[1] > 0x7fffffff) {
    why = "PNM header declares " + std::to_string(numbers[0]) + "x" + std::to_string(numbers[1]) +
          " pixels";
    return std::nullopt;
  }
  ImageHeader h;
  h.format = "pnm";
  h.width_px = static_cast<int>(numbers[0]);
  h.height_px = static_cast<int>(numbers[1]);
  h.channels = (b[1] == '3' || b[1] == '6') ? 3 : 1;
  h.bit_depth = 8;
  return h;
}

}  // namespace

std::optional<ImageHeader> probeImageHeader(const std::uint8_t* bytes, std::size_t size,
                                            std::string& why) {
  static const std::uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= 8 && std::equal(kPng, kPng + 8, bytes)) return probePng(bytes, size, why);
  if (size >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff) {
    return probeJpeg(bytes, size, why);
  }
  if (size >= 2 && bytes[0] == 'B' && bytes[1] == 'M') return probeBmp(bytes, size, why);
  if (size >= 3 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6' && std::isspace(bytes[2])) {
    return probePnm(bytes, size, why);
  }
  why = size == 0 ? "empty: not an image" : "not an image in a format read here (PNG, JPEG, BMP, PNM)";
  return std::nullopt;
}

std::optional<std::string> checkImageHeader(const ImageHeader& header, const ImageLimits& limits) {
  const std::uint64_t pixels =
      static_cast<std::uint64_t>(header.width_px) * static_cast<std::uint64_t>(header.height_px);
  if (header.width_px > limits.max_side_px || header.height_px > limits.max_side_px ||
      pixels > limits.max_pixels) {
    return header.format + " declares " + std::to_string(header.width_px) + "x" +
           std::to_string(header.height_px) + " pixels, beyond the limit of " +
           std::to_string(limits.max_side_px) + " px a side and " +
           std::to_string(limits.max_pixels) + " pixels";
  }
  if (header.bit_depth > 16) {
    return header.format + " declares " + std::to_string(header.bit_depth) + " bits per sample";
  }
  return std::nullopt;
}

cv::Mat decodeImageBytes(const std::uint8_t* bytes, std::size_t size, int imread_flags,
                         const ImageLimits& limits, std::string& why) {
  const std::optional<ImageHeader> header = probeImageHeader(bytes, size, why);
  if (!header) return {};
  if (auto refused = checkImageHeader(*header, limits)) {
    why = *refused;
    return {};
  }
  cv::Mat image;
  try {
    // A Mat header over the bytes: no copy.
    const cv::Mat encoded(1, static_cast<int>(size), CV_8U, const_cast<std::uint8_t*>(bytes));
    image = cv::imdecode(encoded, imread_flags);
  } catch (const cv::Exception& e) {
    why = header->format + " does not decode (" + excerpt(e.err, 80) + ")";
    return {};
  }
  if (image.empty()) {
    why = header->format + " of " + std::to_string(header->width_px) + "x" +
          std::to_string(header->height_px) + " does not decode (corrupt data)";
    return {};
  }
  if (image.cols != header->width_px || image.rows != header->height_px) {
    // The decoder read another header than the one checked: refuse rather than trust it.
    why = header->format + " decoded to " + std::to_string(image.cols) + "x" +
          std::to_string(image.rows) + ", not the declared " + std::to_string(header->width_px) +
          "x" + std::to_string(header->height_px);
    return {};
  }
  return image;
}

cv::Mat readImageFile(const std::string& path, int imread_flags, const ImageLimits& limits) {
  const std::string bytes = readInputFile(path, "image", kMaxImageFileBytes);
  std::string why;
  cv::Mat image = decodeImageBytes(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                   bytes.size(), imread_flags, limits, why);
  if (image.empty()) throw std::runtime_error(path + ": " + why);
  return image;
}

}  // namespace tankside::core
