#include "tankside/core/model/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace tankside::core {

namespace {

std::string kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& reason) {
  throw InputFileError(path.string() + ": " + reason);
}

std::uint64_t checkStat(const std::filesystem::path& path, const struct stat& st,
                        std::string_view what, std::uint64_t max_bytes) {
  if (!S_ISREG(st.st_mode)) {
    refuse(path, std::string(what) + " must be a regular file, this is " + kindOf(st.st_mode));
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    refuse(path, std::string(what) + " of " + std::to_string(size) +
                     " bytes is larger than the limit of " + std::to_string(max_bytes) + " bytes");
  }
  return size;
}

}  // namespace

FileIdentity fileIdentity(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return {static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}

std::uint64_t checkInputFile(const std::filesystem::path& path, std::string_view what,
                             std::uint64_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    refuse(path, "cannot open the " + std::string(what) + ": " + std::strerror(errno));
  }
  return checkStat(path, st, what, max_bytes);
}

std::string readInputFile(const std::filesystem::path& path, std::string_view what,
                          std::uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO with no writer would otherwise wait for one.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) refuse(path, "cannot open the " + std::string(what) + ": " + std::strerror(errno));
  const struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  std::string text;
  {
    if (::fstat(fd, &st) != 0) refuse(path, std::string("cannot stat: ") + std::strerror(errno));
    const std::uint64_t size = checkStat(path, st, what, max_bytes);
    text.resize(static_cast<std::size_t>(size));
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) refuse(path, "read failed: " + std::string(std::strerror(errno)));
      if (n == 0) break;  // shrank under us: use what there is
      done += static_cast<std::size_t>(n);
    }
    text.resize(done);
  }
  return text;
}

std::string excerpt(std::string_view text, std::size_t max_chars) {
  std::string out;
  const std::size_t kept = std::min(text.size(), max_chars);
  out.reserve(kept + 24);
  for (std::size_t i = 0; i < kept; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (text.size() > kept) out += "...(+" + std::to_string(text.size() - kept) + " chars)";
  return out;
}

}  // namespace tankside::core
