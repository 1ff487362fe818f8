#pragma once
// Random-access bytes for the MCAP reader: a file read with positioned reads, or a buffer in
// memory (tests, fuzzing). Reads past the end return fewer bytes, never fail silently.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tankside::core::log {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  // Reads up to `size` bytes at `offset` into `out` (resized to what was read). Throws
  // std::runtime_error for an I/O error of the system.
  virtual void read(std::uint64_t offset, std::uint64_t size, std::vector<std::uint8_t>& out) const = 0;
};

class FileByteSource : public ByteSource {
 public:
  // Throws std::runtime_error naming the path when it cannot be opened.
  explicit FileByteSource(const std::string& path);
  ~FileByteSource() override;
  FileByteSource(const FileByteSource&) = delete;
  FileByteSource& operator=(const FileByteSource&) = delete;

  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, std::uint64_t size, std::vector<std::uint8_t>& out) const override;

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

class MemoryByteSource : public ByteSource {
 public:
  // Does not copy: `data` must outlive the source.
  MemoryByteSource(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, std::uint64_t size, std::vector<std::uint8_t>& out) const override;

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

}  // namespace tankside::core::log
