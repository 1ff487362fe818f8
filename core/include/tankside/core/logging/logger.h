#pragma once
// A small logging facility: levels, pluggable sinks (the station shows records in a dock;
// the CLI writes them to stderr) and rate limiting for per-frame warnings.

#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace tankside::core {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

const char* logLevelName(LogLevel level);

struct LogRecord {
  LogLevel level = LogLevel::kInfo;
  std::chrono::system_clock::time_point time;
  std::string component;  // "laser", "link", "params", ...
  std::string message;
  // For a rate-limited record: how many records of the same key were held back since the
  // previous one was written.
  std::uint64_t suppressed = 0;
};

// "W 22:41:07.123 laser: no laser light (3 more suppressed)".
std::string formatLogRecord(const LogRecord& record);

class LogSink {
 public:
  virtual ~LogSink() = default;
  // Called with the logger's sink lock held; must not log.
  virtual void write(const LogRecord& record) = 0;
};

// Writes formatted records, one per line.
class StreamLogSink : public LogSink {
 public:
  explicit StreamLogSink(std::ostream& out) : out_(out) {}
  void write(const LogRecord& record) override;

 private:
  std::ostream& out_;
};

// Keeps the most recent records in memory.
class MemoryLogSink : public LogSink {
 public:
  explicit MemoryLogSink(std::size_t capacity = 1000) : capacity_(capacity) {}
  void write(const LogRecord& record) override;
  std::vector<LogRecord> records() const;

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::vector<LogRecord> records_;  // guarded by mutex_
};

class Logger {
 public:
  using SteadyClock = std::function<std::chrono::steady_clock::time_point()>;

  // The clock drives rate limiting only; tests pass their own.
  explicit Logger(SteadyClock clock = [] { return std::chrono::steady_clock::now(); });

  void addSink(std::shared_ptr<LogSink> sink);
  void removeSink(const std::shared_ptr<LogSink>& sink);
  std::size_t sinkCount() const;
  void setMinimumLevel(LogLevel level);
  LogLevel minimumLevel() const;

  void log(LogLevel level, std::string_view component, std::string_view message);
  void debug(std::string_view component, std::string_view message);
  void info(std::string_view component, std::string_view message);
  void warning(std::string_view component, std::string_view message);
  void error(std::string_view component, std::string_view message);

  // Writes at most one record per `key` every `interval`; the next record written for the key
  // reports how many were held back in between.
  void logEvery(std::string_view key, std::chrono::steady_clock::duration interval,
                LogLevel level, std::string_view component, std::string_view message);

 private:
  void dispatch(LogRecord record);

  SteadyClock clock_;
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<LogSink>> sinks_;  // guarded by mutex_
  LogLevel minimum_level_ = LogLevel::kInfo;     // guarded by mutex_
  struct RateState {
    std::chrono::steady_clock::time_point last_written;
    std::uint64_t suppressed = 0;
  };
  std::map<std::string, RateState, std::less<>> rate_states_;  // guarded by mutex_
};

// The process-wide logger that library code reports to. Sinks are added by the program
// (stderr for the CLI, the log dock for the station).
Logger& processLogger();

}  // namespace tankside::core
