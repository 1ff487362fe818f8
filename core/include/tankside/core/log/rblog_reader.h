#pragma once
// Reader of the range-bearing text log (.rblog, version 1), the plain-text way in for data
// from other vehicles and public datasets. The format is a contract (see README, "Text logs").
//
// The reader never guesses: a line that does not parse, an unknown record, a wrong field
// count, a non-finite number where one is required, a reading that implausibleReading()
// refuses (a magnitude beyond 1e6, an id beyond kMaxLandmarkId), a line longer than
// kMaxRblogLineBytes or time going backwards stops it with RblogError, whose message is
// "FILE:LINE: reason" (tokens quoted from the line cut to 40 characters). Everything read
// before stays valid. readRblogFile() reads only a regular file of at most kMaxRblogFileBytes.
//
// Landmark lines with the same time stamp are one observation set: they come out as one
// LandmarkSightings event. Every event's capture and receive stamps are the line's time.

#include <cstdint>
#include <istream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tankside/core/model/sensor_event.h"

namespace tankside::core {

// Limits of what is read: a longer line is refused with its line; a larger file, a missing one
// or one that is no regular file, with line 0 and a message that names the file alone.
inline constexpr std::size_t kMaxRblogLineBytes = 1u << 20;
inline constexpr std::uint64_t kMaxRblogFileBytes = 512ull << 20;

class RblogError : public std::runtime_error {
 public:
  RblogError(std::string source, std::size_t line, const std::string& reason);
  const std::string& source() const { return source_; }
  std::size_t line() const { return line_; }

 private:
  std::string source_;
  std::size_t line_;
};

class RblogReader {
 public:
  // `source` names the input in messages (usually the file path). The stream must outlive
  // the reader.
  RblogReader(std::istream& in, std::string source);

  // The next event in file order, or nullopt at the end. Throws RblogError.
  std::optional<SensorEvent> next();

  // 1-based number of the last line read.
  std::size_t lineNumber() const { return line_number_; }

 private:
  struct Line {
    std::size_t number = 0;
    double t = 0.0;
    std::string kind;
    std::vector<std::string> fields;
  };
  std::optional<Line> readLine();
  bool readBoundedLine(std::string& raw);  // false at the end; throws past kMaxRblogLineBytes
  SensorEvent toEvent(const Line& line);
  [[noreturn]] void fail(std::size_t line, const std::string& reason) const;
  EventHeader header(double t);

  std::istream& in_;
  std::string source_;
  std::size_t line_number_ = 0;
  bool saw_version_ = false;
  double last_t_ = -1e300;
  std::optional<Line> pending_;  // a line read ahead while collecting an observation set
  std::uint64_t sequence_ = 0;
};

// Reads a whole file. Throws RblogError (a missing file is line 0).
std::vector<SensorEvent> readRblogFile(const std::string& path);

}  // namespace tankside::core
