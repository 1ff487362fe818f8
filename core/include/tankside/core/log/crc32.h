#pragma once
// CRC-32 as MCAP uses it (the IEEE 802.3 / zlib polynomial, reflected, initial and final
// value 0xFFFFFFFF), computed incrementally so that a writer can checksum a whole data
// section as it streams out.

#include <cstddef>
#include <cstdint>

namespace tankside::core::log {

class Crc32 {
 public:
  void update(const void* data, std::size_t size);
  std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }
  void reset() { state_ = 0xFFFFFFFFu; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

std::uint32_t crc32(const void* data, std::size_t size);

}  // namespace tankside::core::log
