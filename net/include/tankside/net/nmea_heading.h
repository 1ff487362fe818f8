#pragma once
// Compass headings from NMEA 0183 sentences: HDG (heading, deviation, variation), HDT (true
// heading) and HDM (magnetic heading), any talker ("$HCHDG", "$HEHDT", ...), each with its
// checksum required (the XOR of the characters between '$' and '*', two hex digits).
//
// NMEA gives degrees clockwise from north; Tankside's headings are radians counter-clockwise
// from the world's +x axis. With the world's x to the east and y to the north,
// heading_rad = pi/2 - heading_deg * pi/180, wrapped to (-pi, pi].

#include <optional>
#include <string>
#include <string_view>

namespace tankside::net {

struct NmeaHeading {
  std::string sentence;  // "HDG", "HDT" or "HDM"
  double heading_deg = 0.0;  // clockwise from north; HDG with deviation and variation applied
  double heading_rad = 0.0;  // Tankside's convention (above)
};

struct NmeaParse {
  enum class Kind {
    kHeading,      // `heading` holds it
    kOther,        // a valid sentence of another type (ignored)
    kBadChecksum,  // well formed, but the checksum does not match
    kGarbage,      // not an NMEA sentence, or a heading sentence with bad fields
  };
  Kind kind = Kind::kGarbage;
  std::optional<NmeaHeading> heading;
  std::string why;  // for kBadChecksum and kGarbage
};

// One line, with or without its trailing CR/LF. Never throws.
NmeaParse parseNmeaHeading(std::string_view line);

double nmeaDegreesToHeadingRad(double heading_deg);

}  // namespace tankside::net
