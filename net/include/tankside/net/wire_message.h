#pragma once
// One published message of the vehicle link as it travels: topic, envelope, payload
// (net/PROTOCOL.md, "Published messages"). Encoding and checking only; no socket here.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tankside::net {

struct WireMessage {
  std::string topic;
  std::uint32_t protocol = 0;
  std::uint64_t vehicle_session = 0;
  std::uint64_t sequence = 0;
  std::string schema;           // full protobuf name of the payload
  std::int64_t capture_ns = 0;  // vehicle clock
  std::int64_t publish_ns = 0;  // vehicle clock
  std::string payload;          // the serialized message, as a mission log stores it
};

// The three frames: topic, envelope, payload.
std::vector<std::string> encodeWireMessage(const WireMessage& message);

struct WireDecode {
  std::optional<WireMessage> message;
  std::string why;  // when there is no message: what is wrong, for the log and the counters
  std::string kind; // "frames", "oversized", "envelope", "version", "schema", "payload"
};

// Checks everything a receiver relies on: three frames, sizes within the limits, the
// envelope, the protocol version, a known schema and a payload that parses as it. Never
// throws on bad bytes.
WireDecode decodeWireMessage(std::vector<std::string> frames);

}  // namespace tankside::net
