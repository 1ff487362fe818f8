#include "tankside/net/line_reader.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace tankside::net {

namespace {

speed_t baudConstant(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: return 0;
  }
}

}  // namespace

LineReader::LineReader(const std::string& path, int baud, std::size_t max_line_bytes)
    : path_(path), max_line_bytes_(max_line_bytes < 16 ? 16 : max_line_bytes) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) == 0) regular_ = S_ISREG(st.st_mode);
  terminal_ = ::isatty(fd_) == 1;
  if (terminal_) {
    const speed_t speed = baudConstant(baud);
    if (speed == 0) {
      ::close(fd_);
      throw std::runtime_error(path + ": baud rate " + std::to_string(baud) + " is not one termios has");
    }
    termios tio{};
    if (::tcgetattr(fd_, &tio) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error(path + ": cannot read the port settings: " + why);
    }
    ::cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    ::cfsetispeed(&tio, speed);
    ::cfsetospeed(&tio, speed);
    if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error(path + ": cannot set " + std::to_string(baud) + " baud: " + why);
    }
  }
}

LineReader::~LineReader() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<LineReader::Line> LineReader::takeBuffered() {
  while (true) {
    const std::size_t newline = buffer_.find('\n');
    if (newline == std::string::npos) {
      if (buffer_.size() > max_line_bytes_) {
        Line line{buffer_.substr(0, max_line_bytes_), true};
        buffer_.clear();
        const bool report = !discarding_;
        discarding_ = true;
        if (report) return line;
      }
      return std::nullopt;
    }
    std::string text = buffer_.substr(0, newline);
    buffer_.erase(0, newline + 1);
    if (discarding_) {
      discarding_ = false;  // the rest of a line already reported as too long
      continue;
    }
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.size() > max_line_bytes_) return Line{text.substr(0, max_line_bytes_), true};
    return Line{std::move(text), false};
  }
}

std::optional<LineReader::Line> LineReader::readLine(std::chrono::milliseconds timeout) {
  if (auto line = takeBuffered()) return line;
  if (ended()) return std::nullopt;
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready < 0) {
    if (errno == EINTR) return std::nullopt;
    end_reason_ = std::string("device disappeared: ") + std::strerror(errno);
    return std::nullopt;
  }
  if (ready == 0) return std::nullopt;
  char chunk[512];
  const ssize_t n = ::read(fd_, chunk, sizeof(chunk));
  if (n > 0) {
    buffer_.append(chunk, static_cast<std::size_t>(n));
    return takeBuffered();
  }
  if (n == 0) {
    if (terminal_ && (p.revents & POLLHUP) == 0) return std::nullopt;
    end_reason_ = regular_ ? "end of file" : "device disappeared: the other side closed";
  } else if (errno != EAGAIN && errno != EINTR) {
    end_reason_ = std::string("device disappeared: ") + std::strerror(errno);
  }
  if (ended() && !buffer_.empty() && !discarding_) {
    Line last{std::move(buffer_), false};
    buffer_.clear();
    return last;
  }
  return std::nullopt;
}

}  // namespace tankside::net
