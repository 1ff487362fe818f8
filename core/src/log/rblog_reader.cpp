#include "tankside/core/log/rblog_reader.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "tankside/core/model/input_file.h"
#include "tankside/core/model/reading_check.h"

namespace tankside::core {

namespace {

std::string_view trim(std::string_view s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string_view::npos) return {};
  const auto end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> splitFields(std::string_view s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > start) out.emplace_back(s.substr(start, i - start));
  }
  return out;
}

// Parses a whole field as a double ("nan" and "inf" included); nullopt if it is not one.
std::optional<double> parseNumber(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const char* begin = text.data();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

}  // namespace

RblogError::RblogError(std::string source, std::size_t line, const std::string& reason)
    : std::runtime_error(line == 0 ? source + ": " + reason  // the file as a whole, no line
                                   : source + ":" + std::to_string(line) + ": " + reason),
      source_(std::move(source)),
      line_(line) {}

RblogReader::RblogReader(std::istream& in, std::string source)
    : in_(in), source_(std::move(source)) {}

bool RblogReader::readBoundedLine(std::string& raw) {
  raw.clear();
  std::streambuf* buffer = in_.rdbuf();
  if (buffer == nullptr || !in_.good()) return false;
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in_.setstate(std::ios::eofbit);
      return !raw.empty();
    }
    if (c == '\n') return true;
    if (raw.size() >= kMaxRblogLineBytes) {
      fail(line_number_ + 1, "line longer than the limit of " + std::to_string(kMaxRblogLineBytes) +
                                 " bytes");
    }
    raw.push_back(static_cast<char>(c));
  }
}

void RblogReader::fail(std::size_t line, const std::string& reason) const {
  throw RblogError(source_, line, excerpt(reason, 180));
}

EventHeader RblogReader::header(double t) {
  EventHeader h;
  h.capture = Stamp::fromSeconds(t);
  h.receive = h.capture;
  h.sequence = ++sequence_;
  return h;
}

std::optional<RblogReader::Line> RblogReader::readLine() {
  std::string raw;
  while (readBoundedLine(raw)) {
    ++line_number_;
    const std::string_view text = trim(raw);
    if (!saw_version_) {
      if (text.empty()) continue;
      if (text != "# rblog 1") {
        fail(line_number_, "not an rblog file: the first line must be '# rblog 1', found '" +
                               excerpt(text) + "'");
      }
      saw_version_ = true;
      continue;
    }
    const std::string_view content = trim(text.substr(0, text.find('#')));
    if (content.empty()) continue;
    std::vector<std::string> fields = splitFields(content);
    if (fields.size() < 2) fail(line_number_, "expected '<t> <record> ...', got '" + excerpt(content) + "'");
    const auto t = parseNumber(fields[0]);
    if (!t) fail(line_number_, "time '" + excerpt(fields[0]) + "' is not a number");
    if (!std::isfinite(*t)) fail(line_number_, "time " + excerpt(fields[0]) + " is not finite");
    // Stamps are 64-bit nanoseconds: about +-292 years.
    if (std::abs(*t) > 9.0e9) fail(line_number_, "time " + excerpt(fields[0]) + " s is out of range (|t| <= 9e9 s)");
    if (*t < last_t_) {
      std::ostringstream why;
      why.precision(17);
      why << "time goes backwards (" << *t << " after " << last_t_ << ")";
      fail(line_number_, why.str());
    }
    last_t_ = *t;
    Line line;
    line.number = line_number_;
    line.t = *t;
    line.kind = fields[1];
    line.fields.assign(fields.begin() + 2, fields.end());
    return line;
  }
  if (in_.bad()) fail(line_number_, "read error");
  if (!saw_version_) fail(line_number_, "empty file: no '# rblog 1' line");
  return std::nullopt;
}

std::optional<SensorEvent> RblogReader::next() {
  std::optional<Line> line = pending_ ? std::move(pending_) : readLine();
  pending_.reset();
  if (!line) return std::nullopt;
  if (line->kind != "landmark") {
    SensorEvent event = toEvent(*line);
    if (auto why = implausibleReading(event)) fail(line->number, *why);
    return event;
  }

  // Collect the observation set: every landmark line with this time stamp.
  LandmarkSightings set;
  set.header = header(line->t);
  for (;;) {
    const auto& f = line->fields;
    if (f.size() != 2 && f.size() != 3) {
      fail(line->number, "landmark: expected 2 or 3 fields, got " + std::to_string(f.size()));
    }
    LandmarkSighting s;
    const auto range = parseNumber(f[0]);
    const auto bearing = parseNumber(f[1]);
    if (!range || !std::isfinite(*range)) fail(line->number, "landmark: range '" + excerpt(f[0]) + "' is not a finite number");
    if (!bearing || !std::isfinite(*bearing)) fail(line->number, "landmark: bearing '" + excerpt(f[1]) + "' is not a finite number");
    if (*range < 0.0) fail(line->number, "landmark: range " + excerpt(f[0]) + " is negative");
    if (*range > kMaxReadingMagnitude || std::abs(*bearing) > kMaxReadingMagnitude) {
      fail(line->number, "landmark: range or bearing beyond the limit of 1e6");
    }
    s.range_m = *range;
    s.bearing_rad = *bearing;
    if (f.size() == 3) {
      int id = 0;
      const char* end = f[2].data() + f[2].size();
      const auto [ptr, ec] = std::from_chars(f[2].data(), end, id);
      if (ec != std::errc() || ptr != end || id < 0 || id > kMaxLandmarkId) {
        fail(line->number, "landmark: id '" + excerpt(f[2]) + "' is not an integer in [0, " +
                               std::to_string(kMaxLandmarkId) + "]");
      }
      s.id = id;
    }
    set.sightings.push_back(s);
    std::optional<Line> following = readLine();
    if (!following || following->kind != "landmark" || following->t != line->t) {
      pending_ = std::move(following);
      break;
    }
    line = std::move(following);
  }
  return set;
}

SensorEvent RblogReader::toEvent(const Line& line) {
  const auto& f = line.fields;
  const std::string& kind = line.kind;
  const auto expect = [&](std::size_t n) {
    if (f.size() != n) {
      fail(line.number, kind + ": expected " + std::to_string(n) + " field" + (n == 1 ? "" : "s") +
                            ", got " + std::to_string(f.size()));
    }
  };
  const auto number = [&](std::size_t i, const char* what) {
    const auto v = parseNumber(f[i]);
    if (!v || !std::isfinite(*v)) {
      fail(line.number, kind + ": " + what + " '" + excerpt(f[i]) + "' is not a finite number");
    }
    return *v;
  };

  if (kind == "odom_vw") {
    expect(2);
    return VelocityOdometry{header(line.t), number(0, "v"), number(1, "w")};
  }
  if (kind == "odom_delta") {
    expect(3);
    return PoseDeltaOdometry{header(line.t), Pose2(number(0, "dx"), number(1, "dy"), number(2, "dtheta"))};
  }
  if (kind == "vo") {
    expect(2);
    TranslationOdometry vo{header(line.t)};
    vo.delta_m = {number(0, "dx"), number(1, "dy")};
    return vo;
  }
  if (kind == "heading") {
    expect(1);
    return HeadingMeasurement{header(line.t), number(0, "theta"), 0.0};
  }
  if (kind == "truth") {
    expect(3);
    return GroundTruthPose{header(line.t), Pose2(number(0, "x"), number(1, "y"), number(2, "theta"))};
  }
  if (kind == "truth_landmark") {
    expect(3);
    int id = 0;
    const char* end = f[0].data() + f[0].size();
    const auto [ptr, ec] = std::from_chars(f[0].data(), end, id);
    if (ec != std::errc() || ptr != end || id < 0) {
      fail(line.number, "truth_landmark: id '" + excerpt(f[0]) + "' is not an integer >= 0");
    }
    GroundTruthLandmark lm{header(line.t)};
    lm.id = id;
    lm.position_m = {number(1, "x"), number(2, "y")};
    return lm;
  }
  if (kind == "scan") {
    if (f.size() < 4) {
      fail(line.number, "scan: expected angle_min, angle_increment, max_range and at least one range, got " +
                            std::to_string(f.size()) + " fields");
    }
    const double angle_min = number(0, "angle_min");
    const double increment = number(1, "angle_increment");
    const double max_range = number(2, "max_range");
    if (max_range <= 0.0) fail(line.number, "scan: max_range " + excerpt(f[2]) + " must be > 0");
    std::vector<double> ranges;
    ranges.reserve(f.size() - 3);
    for (std::size_t i = 3; i < f.size(); ++i) {
      const auto r = parseNumber(f[i]);
      if (!r) fail(line.number, "scan: range " + std::to_string(i - 2) + " '" + excerpt(f[i]) + "' is not a number");
      ranges.push_back(*r);  // nan, inf, <= 0 and >= max_range: no return
    }
    return RangeScanEvent{header(line.t), RangeScan::fromEvenBeams(angle_min, increment, max_range, ranges)};
  }
  fail(line.number, "unknown record type '" + excerpt(kind) + "'");
}

std::vector<SensorEvent> readRblogFile(const std::string& path) {
  try {
    checkInputFile(path, "rblog log", kMaxRblogFileBytes);
  } catch (const InputFileError& e) {
    throw RblogError(path, 0, std::string(e.what()).substr(path.size() + 2));
  }
  std::ifstream in(path);
  if (!in) throw RblogError(path, 0, "cannot open the file");
  RblogReader reader(in, path);
  std::vector<SensorEvent> events;
  while (auto e = reader.next()) events.push_back(std::move(*e));
  return events;
}

}  // namespace tankside::core
