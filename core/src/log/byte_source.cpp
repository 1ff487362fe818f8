#include "tankside/core/log/byte_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace tankside::core::log {

FileByteSource::FileByteSource(const std::string& path) : path_(path) {
  // O_NONBLOCK: a FIFO with no writer would otherwise block the open; it is refused below.
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    throw std::runtime_error(path + ": not a regular file (a directory, FIFO or device)");
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
}

FileByteSource::~FileByteSource() {
  if (fd_ >= 0) ::close(fd_);
}

void FileByteSource::read(std::uint64_t offset, std::uint64_t size,
                          std::vector<std::uint8_t>& out) const {
  const std::uint64_t available = offset >= size_ ? 0 : std::min(size, size_ - offset);
  out.resize(static_cast<std::size_t>(available));
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::pread(fd_, out.data() + done, out.size() - done,
                              static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(path_ + ": read failed: " + std::strerror(errno));
    if (n == 0) break;  // the file shrank under us: report what there is
    done += static_cast<std::size_t>(n);
  }
  out.resize(done);
}

void MemoryByteSource::read(std::uint64_t offset, std::uint64_t size,
                            std::vector<std::uint8_t>& out) const {
  const std::uint64_t available = offset >= size_ ? 0 : std::min<std::uint64_t>(size, size_ - offset);
  out.assign(data_ + (offset >= size_ ? size_ : offset),
             data_ + (offset >= size_ ? size_ : offset) + available);
}

}  // namespace tankside::core::log
