#pragma once
// The constants of the vehicle link's wire protocol (net/PROTOCOL.md). A change of anything
// here that a peer can see changes kProtocolVersion.

#include <cstddef>
#include <cstdint>

namespace tankside::net {

inline constexpr std::uint32_t kProtocolVersion = 1;

// The vehicle binds its data stream (PUB) on the endpoint's port and its request channel
// (ROUTER) on the next one.
inline constexpr std::uint16_t kRequestPortOffset = 1;
inline constexpr std::uint16_t kDefaultPort = 5600;
inline constexpr const char* kDefaultBindHost = "127.0.0.1";

// Limits of what a receiver accepts; anything larger is dropped and counted as malformed.
inline constexpr std::size_t kMaxTopicBytes = 128;
inline constexpr std::size_t kMaxEnvelopeBytes = 512;
inline constexpr std::size_t kMaxPayloadBytes = 16u << 20;
inline constexpr std::size_t kMaxRequestBytes = 64u << 10;

// Topics of the link that a mission log does not define (core/log/mission_topics.h has the
// sensor topics, which the link uses unchanged).
inline constexpr const char* kHeartbeatTopic = "/link/heartbeat";
inline constexpr const char* kDescriptionTopic = "/vehicle/description";
inline constexpr const char* kTelemetryTopic = "/vehicle/telemetry";

inline constexpr double kHeartbeatPeriodS = 0.1;
inline constexpr double kLinkLostAfterS = 1.0;
inline constexpr double kTelemetryPeriodS = 0.05;
inline constexpr double kDescriptionPeriodS = 2.0;
// The station probes the clock (and shows the vehicle it is alive) at this period.
inline constexpr double kPingPeriodS = 0.2;
// A pilot role holder silent for this long loses the role (the vehicle stays stopped).
inline constexpr double kPilotRoleExpiryS = 3.0;
// While piloting, set-points go out at this rate.
inline constexpr double kPilotCommandRateHz = 20.0;

}  // namespace tankside::net
