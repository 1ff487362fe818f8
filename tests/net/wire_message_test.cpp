#include "tankside/net/wire_message.h"

#include <gtest/gtest.h>

#include "tankside/net/link_protocol.h"
#include "tankside/sensors.pb.h"

namespace tankside::net {
namespace {

WireMessage heading(std::uint64_t sequence) {
  tankside::Heading h;
  h.set_heading_rad(0.25);
  WireMessage m;
  m.topic = "/compass/heading";
  m.protocol = kProtocolVersion;
  m.vehicle_session = 42;
  m.sequence = sequence;
  m.schema = "tankside.Heading";
  m.capture_ns = 1'000;
  m.publish_ns = 2'000;
  m.payload = h.SerializeAsString();
  return m;
}

TEST(WireMessage, RoundTripKeepsEveryFieldAndThePayloadBytes) {
  const WireMessage m = heading(7);
  const WireDecode d = decodeWireMessage(encodeWireMessage(m));
  ASSERT_TRUE(d.message) << d.why;
  EXPECT_EQ(d.message->topic, m.topic);
  EXPECT_EQ(d.message->vehicle_session, 42u);
  EXPECT_EQ(d.message->sequence, 7u);
  EXPECT_EQ(d.message->schema, "tankside.Heading");
  EXPECT_EQ(d.message->capture_ns, 1'000);
  EXPECT_EQ(d.message->publish_ns, 2'000);
  EXPECT_EQ(d.message->payload, m.payload);
}

TEST(WireMessage, RefusesEachKindOfBadMessageWithItsReason) {
  auto frames = encodeWireMessage(heading(1));
  EXPECT_EQ(decodeWireMessage({frames[0], frames[1]}).kind, "frames");
  EXPECT_EQ(decodeWireMessage({"no-slash", frames[1], frames[2]}).kind, "frames");
  EXPECT_EQ(decodeWireMessage({frames[0], frames[1].substr(0, 3), frames[2]}).kind, "envelope");
  EXPECT_EQ(decodeWireMessage({frames[0], std::string(kMaxEnvelopeBytes + 1, 'x'), frames[2]}).kind, "oversized");
  EXPECT_EQ(decodeWireMessage({frames[0], frames[1], std::string(kMaxPayloadBytes + 1, '\0')}).kind, "oversized");
  WireMessage wrong_version = heading(1);
  wrong_version.protocol = 99;
  const WireDecode v = decodeWireMessage(encodeWireMessage(wrong_version));
  EXPECT_EQ(v.kind, "version");
  EXPECT_NE(v.why.find("protocol 99"), std::string::npos) << v.why;
  WireMessage unknown = heading(1);
  unknown.schema = "tankside.NoSuchThing";
  EXPECT_EQ(decodeWireMessage(encodeWireMessage(unknown)).kind, "schema");
  WireMessage bad_payload = heading(1);
  bad_payload.payload = "\xff\xff\xff";
  EXPECT_EQ(decodeWireMessage(encodeWireMessage(bad_payload)).kind, "payload");
}

}  // namespace
}  // namespace tankside::net
