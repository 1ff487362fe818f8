#pragma once
// Opening files the user names as inputs (logs, presets, calibrations, scenarios, images)
// without trusting them: only a regular file is read (a FIFO would block, a character device
// such as /dev/zero never ends, a directory is not a file), and a file is read whole only up
// to a stated size. Sizes are bytes.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tankside::core {

// what() is "PATH: reason", under 200 characters apart from the path.
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Whole-file reads of text inputs (presets, calibrations, scenarios) stop here. A real one is a
// few kilobytes; a YAML parser holds some hundred bytes per node, so a file of many megabytes
// of tiny nodes would cost gigabytes before a limit on its entries could refuse it.
inline constexpr std::uint64_t kMaxTextFileBytes = 1ull << 20;

// Identity of a file through any link to it (symlinks followed, hard links alike).
struct FileIdentity {
  std::uint64_t device = 0;
  std::uint64_t inode = 0;
  bool operator==(const FileIdentity&) const = default;
};

// The identity of what `path` names now, or nullopt-like {0,0} when nothing is there.
FileIdentity fileIdentity(const std::filesystem::path& path);

// Throws InputFileError naming `path` unless it is a regular file (following symlinks) of at
// most `max_bytes`; `what` names the role in the message ("preset", "rblog log"). Returns the
// size in bytes. Never opens the file, so a FIFO cannot block it.
std::uint64_t checkInputFile(const std::filesystem::path& path, std::string_view what,
                             std::uint64_t max_bytes);

// Reads a regular file of at most `max_bytes` whole. The check and the read are made on the
// same open descriptor, so a file swapped for a FIFO in between still cannot block or grow
// past the limit. Throws InputFileError naming the path.
std::string readInputFile(const std::filesystem::path& path, std::string_view what,
                          std::uint64_t max_bytes = kMaxTextFileBytes);

// `text` for a message: at most `max_chars` characters, with the size of what was cut,
// control characters shown as '?'. "abc…(+9999 chars)".
std::string excerpt(std::string_view text, std::size_t max_chars = 40);

}  // namespace tankside::core
