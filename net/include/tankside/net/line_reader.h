#pragma once
// Lines of text from a serial port (termios: raw 8N1 at the given baud rate), a
// pseudo-terminal, a FIFO or a plain file, for the compass bridge. A line longer than
// max_line_bytes is cut and reported as such. A device that disappears (unplugged, its
// other side closed) ends the reader with the reason; reopen it to try again.

#include <chrono>
#include <optional>
#include <string>

namespace tankside::net {

class LineReader {
 public:
  // Throws std::runtime_error naming the path and the reason (no such device, permission,
  // a baud rate termios does not have).
  LineReader(const std::string& path, int baud, std::size_t max_line_bytes = 256);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  struct Line {
    std::string text;
    bool truncated = false;
  };
  // The next line within `timeout`, or nullopt (none yet, or the reader ended: see ended()).
  std::optional<Line> readLine(std::chrono::milliseconds timeout);
  bool ended() const { return !end_reason_.empty(); }
  // "end of file", "device disappeared: Input/output error", ...
  const std::string& endReason() const { return end_reason_; }
  bool isTerminal() const { return terminal_; }
  bool isRegularFile() const { return regular_; }

 private:
  std::optional<Line> takeBuffered();

  std::string path_;
  int fd_ = -1;
  bool terminal_ = false;
  bool regular_ = false;
  std::size_t max_line_bytes_;
  std::string buffer_;
  bool discarding_ = false;  // inside a line that was too long
  std::string end_reason_;
};

}  // namespace tankside::net
