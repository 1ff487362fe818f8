#include "tankside/net/nmea_heading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace tankside::net {
namespace {

std::string withChecksum(const std::string& body) {
  unsigned sum = 0;
  for (const char c : body) sum ^= static_cast<unsigned char>(c);
  char hex[4];
  std::snprintf(hex, sizeof(hex), "%02X", sum);
  return "$" + body + "*" + hex;
}

TEST(NmeaHeading, ReadsHdtHdmAndHdgWithDeviationAndVariation) {
  const NmeaParse t = parseNmeaHeading(withChecksum("HEHDT,90.0,T") + "\r\n");
  ASSERT_EQ(t.kind, NmeaParse::Kind::kHeading) << t.why;
  EXPECT_EQ(t.heading->sentence, "HDT");
  EXPECT_NEAR(t.heading->heading_rad, 0.0, 1e-12);  // east is world +x
  const NmeaParse m = parseNmeaHeading(withChecksum("HCHDM,0.0,M"));
  ASSERT_EQ(m.kind, NmeaParse::Kind::kHeading);
  EXPECT_NEAR(m.heading->heading_rad, M_PI / 2.0, 1e-12);  // north is +y
  const NmeaParse g = parseNmeaHeading(withChecksum("HCHDG,98.3,1.5,E,12.6,W"));
  ASSERT_EQ(g.kind, NmeaParse::Kind::kHeading) << g.why;
  EXPECT_NEAR(g.heading->heading_deg, 98.3 + 1.5 - 12.6, 1e-9);
  EXPECT_NEAR(parseNmeaHeading(withChecksum("HEHDT,180.0,T")).heading->heading_rad, -M_PI / 2.0, 1e-12);
}

TEST(NmeaHeading, RefusesBadChecksumsAndGarbage) {
  std::string line = withChecksum("HEHDT,90.0,T");
  line[line.size() - 1] = line[line.size() - 1] == '0' ? '1' : '0';
  const NmeaParse bad = parseNmeaHeading(line);
  EXPECT_EQ(bad.kind, NmeaParse::Kind::kBadChecksum);
  EXPECT_NE(bad.why.find("computed"), std::string::npos);
  for (const std::string& garbage :
       {std::string(""), std::string("hello"), std::string("$HEHDT,90.0,T"), std::string("$HEHDT,90.0,T*ZZ"),
        withChecksum("HEHDT,abc,T"), withChecksum("HEHDT,400,T"), withChecksum("HEHDT,90.0,M"),
        withChecksum("HCHDG,98.3,1.5,X,12.6,W"), withChecksum("XX,1"), std::string(200, '$')}) {
    EXPECT_EQ(parseNmeaHeading(garbage).kind, NmeaParse::Kind::kGarbage) << garbage;
  }
  EXPECT_EQ(parseNmeaHeading(withChecksum("GPGGA,123519,4807.038,N")).kind, NmeaParse::Kind::kOther);
}

}  // namespace
}  // namespace tankside::net
