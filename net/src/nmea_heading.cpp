#include "tankside/net/nmea_heading.h"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <vector>

#include "tankside/core/model/input_file.h"

namespace tankside::net {

namespace {

NmeaParse garbage(std::string why) {
  NmeaParse p;
  p.kind = NmeaParse::Kind::kGarbage;
  p.why = std::move(why);
  return p;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::vector<std::string_view> split(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(text.substr(start));
      return fields;
    }
    fields.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
}

std::optional<double> number(std::string_view field) {
  if (field.empty()) return std::nullopt;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || ptr != field.data() + field.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

// East positive, west negative; an empty field is zero.
std::optional<double> signedAngle(std::string_view value, std::string_view direction) {
  if (value.empty()) return 0.0;
  const auto v = number(value);
  if (!v) return std::nullopt;
  if (direction == "E") return *v;
  if (direction == "W") return -*v;
  return std::nullopt;
}

}  // namespace

double nmeaDegreesToHeadingRad(double heading_deg) {
  const double rad = M_PI / 2.0 - heading_deg * M_PI / 180.0;
  double wrapped = std::remainder(rad, 2.0 * M_PI);
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

NmeaParse parseNmeaHeading(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' ')) line.remove_suffix(1);
  if (line.size() > 82) return garbage("a line of " + std::to_string(line.size()) + " characters (NMEA allows 82)");
  if (line.empty() || line.front() != '$') return garbage("does not start with '$'");
  const std::size_t star = line.rfind('*');
  if (star == std::string_view::npos) return garbage("no checksum ('*hh')");
  if (star + 3 != line.size()) return garbage("the checksum is not two characters at the end");
  const int hi = hexDigit(line[star + 1]);
  const int lo = hexDigit(line[star + 2]);
  if (hi < 0 || lo < 0) return garbage("the checksum is not hexadecimal");
  const std::string_view body = line.substr(1, star - 1);
  unsigned sum = 0;
  for (const char c : body) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) {
      return garbage("a character that NMEA does not use");
    }
    sum ^= static_cast<unsigned char>(c);
  }
  if (sum != static_cast<unsigned>(hi * 16 + lo)) {
    NmeaParse p;
    p.kind = NmeaParse::Kind::kBadChecksum;
    char computed[8];
    std::snprintf(computed, sizeof(computed), "%02X", sum);
    p.why = "checksum " + std::string(line.substr(star + 1)) + ", computed " + computed;
    return p;
  }
  const std::vector<std::string_view> fields = split(body);
  if (fields[0].size() != 5) return garbage("address field '" + core::excerpt(fields[0]) + "' is not 5 characters");
  const std::string_view type = fields[0].substr(2);
  NmeaHeading heading;
  heading.sentence = std::string(type);
  if (type == "HDT" || type == "HDM") {
    if (fields.size() < 3) return garbage(std::string(type) + " with " + std::to_string(fields.size()) + " fields");
    const auto deg = number(fields[1]);
    if (!deg || *deg < 0.0 || *deg > 360.0) return garbage(std::string(type) + ": heading field '" + core::excerpt(fields[1]) + "'");
    if (fields[2] != (type == "HDT" ? "T" : "M")) return garbage(std::string(type) + ": reference field '" + core::excerpt(fields[2]) + "'");
    heading.heading_deg = *deg;
  } else if (type == "HDG") {
    if (fields.size() < 6) return garbage("HDG with " + std::to_string(fields.size()) + " fields where 6 belong");
    const auto deg = number(fields[1]);
    const auto deviation = signedAngle(fields[2], fields[3]);
    const auto variation = signedAngle(fields[4], fields[5]);
    if (!deg || *deg < 0.0 || *deg > 360.0) return garbage("HDG: heading field '" + core::excerpt(fields[1]) + "'");
    if (!deviation || !variation) return garbage("HDG: deviation or variation fields are not a number with E/W");
    heading.heading_deg = std::fmod(*deg + *deviation + *variation + 720.0, 360.0);
  } else {
    NmeaParse p;
    p.kind = NmeaParse::Kind::kOther;
    return p;
  }
  heading.heading_rad = nmeaDegreesToHeadingRad(heading.heading_deg);
  NmeaParse p;
  p.kind = NmeaParse::Kind::kHeading;
  p.heading = std::move(heading);
  return p;
}

}  // namespace tankside::net
