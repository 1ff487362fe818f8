#include "tankside/core/logging/logger.h"

#include <ctime>
#include <ostream>

namespace tankside::core {

const char* logLevelName(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarning: return "warning";
    case LogLevel::kError: return "error";
  }
  return "unknown";
}

std::string formatLogRecord(const LogRecord& record) {
  const auto since_epoch = record.time.time_since_epoch();
  const std::time_t seconds = std::chrono::duration_cast<std::chrono::seconds>(since_epoch).count();
  const auto millis =
      std::chrono::duration_cast<std::chrono::milliseconds>(since_epoch).count() % 1000;
  std::tm local{};
  localtime_r(&seconds, &local);
  char clock[32];
  std::snprintf(clock, sizeof clock, "%02d:%02d:%02d.%03d", local.tm_hour, local.tm_min,
                local.tm_sec, static_cast<int>(millis));
  const char letter = static_cast<char>(std::toupper(logLevelName(record.level)[0]));
  std::string out = std::string(1, letter) + " " + clock + " " + record.component + ": " +
                    record.message;
  if (record.suppressed > 0) {
    out += " (" + std::to_string(record.suppressed) + " more suppressed)";
  }
  return out;
}

void StreamLogSink::write(const LogRecord& record) { out_ << formatLogRecord(record) << '\n'; }

void MemoryLogSink::write(const LogRecord& record) {
  std::lock_guard lock(mutex_);
  if (records_.size() == capacity_ && !records_.empty()) records_.erase(records_.begin());
  records_.push_back(record);
}

std::vector<LogRecord> MemoryLogSink::records() const {
  std::lock_guard lock(mutex_);
  return records_;
}

Logger::Logger(SteadyClock clock) : clock_(std::move(clock)) {}

void Logger::addSink(std::shared_ptr<LogSink> sink) {
  std::lock_guard lock(mutex_);
  sinks_.push_back(std::move(sink));
}

void Logger::removeSink(const std::shared_ptr<LogSink>& sink) {
  std::lock_guard lock(mutex_);
  std::erase(sinks_, sink);
}

std::size_t Logger::sinkCount() const {
  std::lock_guard lock(mutex_);
  return sinks_.size();
}

void Logger::setMinimumLevel(LogLevel level) {
  std::lock_guard lock(mutex_);
  minimum_level_ = level;
}

LogLevel Logger::minimumLevel() const {
  std::lock_guard lock(mutex_);
  return minimum_level_;
}

void Logger::log(LogLevel level, std::string_view component, std::string_view message) {
  LogRecord record;
  record.level = level;
  record.time = std::chrono::system_clock::now();
  record.component = component;
  record.message = message;
  std::lock_guard lock(mutex_);
  if (level < minimum_level_) return;
  dispatch(std::move(record));
}

void Logger::debug(std::string_view c, std::string_view m) { log(LogLevel::kDebug, c, m); }
void Logger::info(std::string_view c, std::string_view m) { log(LogLevel::kInfo, c, m); }
void Logger::warning(std::string_view c, std::string_view m) { log(LogLevel::kWarning, c, m); }
void Logger::error(std::string_view c, std::string_view m) { log(LogLevel::kError, c, m); }

void Logger::logEvery(std::string_view key, std::chrono::steady_clock::duration interval,
                      LogLevel level, std::string_view component, std::string_view message) {
  const auto now = clock_();
  std::lock_guard lock(mutex_);
  if (level < minimum_level_) return;
  auto it = rate_states_.find(key);
  if (it == rate_states_.end()) {
    it = rate_states_.emplace(std::string(key), RateState{now, 0}).first;
  } else if (now - it->second.last_written < interval) {
    ++it->second.suppressed;
    return;
  }
  LogRecord record;
  record.level = level;
  record.time = std::chrono::system_clock::now();
  record.component = component;
  record.message = message;
  record.suppressed = it->second.suppressed;
  it->second.suppressed = 0;
  it->second.last_written = now;
  dispatch(std::move(record));
}

void Logger::dispatch(LogRecord record) {
  for (const auto& sink : sinks_) sink->write(record);
}

Logger& processLogger() {
  static Logger logger;
  return logger;
}

}  // namespace tankside::core
