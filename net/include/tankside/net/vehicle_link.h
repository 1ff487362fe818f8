#pragma once
// The station's side of the link (net/PROTOCOL.md): subscribes to a vehicle's streams and
// speaks its request channel, on threads of its own.
//
// Delivery to the station's consumers:
// - camera frames, decoded on a thread of their own, through a latest-only mailbox per camera
//   (a frame replaced before it was taken is dropped and counted);
// - every other sensor event (headings, odometry, truth...) through one bounded queue in
//   arrival order, and acknowledgements of requests through another; an overflow is counted;
// - every accepted message, undecoded, to a raw tap (the recorder copies the bytes).
// Link health per stream, heartbeats (link lost 1 s after the last one), the clock offset
// from request round trips, and reconnection: the vehicle may start after the station or
// restart, the link comes back by itself.
//
// Piloting: takePilotRole(), then setPilotSetPoint() whenever the stick moves and at least
// every 0.25 s; the link sends the set-point at 20 Hz only while it is fresh, so a station
// that hangs stops sending and the vehicle's failsafe stops the vehicle.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "foxglove/CameraCalibration.pb.h"
#include "tankside/core/model/sensor_event.h"
#include "tankside/link.pb.h"
#include "tankside/net/clock_offset.h"
#include "tankside/net/curve_keys.h"
#include "tankside/net/endpoint.h"
#include "tankside/net/mailbox.h"
#include "tankside/net/stream_health.h"
#include "tankside/net/vehicle_control.h"
#include "tankside/net/wire_message.h"

namespace tankside::net {

struct VehicleLinkOptions {
  Endpoint vehicle{"127.0.0.1", 5600};
  std::string station_name;           // empty: "station-<pid>"
  std::optional<CurveKeyPair> curve;  // the station's key pair, with the vehicle's public key:
  std::string vehicle_public_key;     // CURVE on both channels
  std::size_t event_queue_capacity = 4096;
  std::size_t ack_queue_capacity = 256;
  bool deliver_events = true;  // false: only the raw tap, health and latest state (a recorder)
  bool decode_frames = true;   // false: camera frames are not decoded (no mailbox)
};

struct Ack {
  std::uint64_t request_id = 0;
  std::string kind;  // "pilot", "setting", "role", "describe", "invalid"
  bool accepted = false;
  std::string reason;
  std::int64_t applied_ns = 0;       // vehicle clock
  std::int64_t round_trip_ns = 0;
  std::string pilot_station;
};

struct LinkHealth {
  std::string endpoint;
  bool connected = false;         // a heartbeat arrived within the last second
  double heartbeat_age_s = -1.0;  // -1: none yet
  std::uint64_t heartbeats = 0;
  std::uint64_t link_losses = 0;
  std::uint64_t reconnections = 0;
  std::uint64_t vehicle_restarts = 0;
  std::optional<ClockOffset> clock;  // vehicle minus station
  std::string vehicle_name;
  std::string pilot_station;
  bool pilot_role_held = false;   // this station holds it, as the vehicle last said
  std::uint64_t malformed = 0;    // every message refused, whatever the topic
  std::map<std::string, std::uint64_t> malformed_by_kind;
  std::uint64_t event_queue_overflows = 0;
  std::uint64_t ack_queue_overflows = 0;
  std::uint64_t frames_dropped = 0;
  std::uint64_t requests_sent = 0;
  std::uint64_t requests_unsent = 0;  // the request channel was not connected (within 5 s for a request)
  std::uint64_t set_points_sent = 0;
  std::uint64_t set_points_accepted = 0;  // acknowledged by the vehicle as in force
  std::uint64_t set_points_refused = 0;
  double last_set_point_ack_age_s = -1.0;     // since the last acknowledgement; -1: none
  double last_set_point_round_trip_ms = 0.0;  // of that acknowledgement
  bool last_set_point_accepted = false;
  std::string last_set_point_refusal;         // the vehicle's reason, when it refused one
  std::string last_problem;
  std::vector<StreamStats> streams;
};

class VehicleLink {
 public:
  // Throws std::invalid_argument for bad options (a CURVE key pair without the vehicle's key).
  explicit VehicleLink(VehicleLinkOptions options);
  ~VehicleLink();  // stops the threads
  VehicleLink(const VehicleLink&) = delete;
  VehicleLink& operator=(const VehicleLink&) = delete;

  using RawTap = std::function<void(const WireMessage& message, std::int64_t arrival_ns)>;
  // Called on the receiving thread for every accepted message. Set before start().
  void setRawTap(RawTap tap);

  // Connects (it never fails for an absent vehicle: it keeps trying).
  void start();
  void stop();

  // Consumer side: any thread, one consumer. The signal fires on anything new.
  WakeSignal& signal();
  std::optional<core::SensorEvent> popEvent();
  // The capture stamp of the next event without taking it.
  std::optional<core::Stamp> peekEventCapture() const;
  std::optional<core::ForwardFrame> takeForwardFrame();
  std::optional<core::DownwardFrame> takeDownwardFrame();
  std::optional<core::Stamp> peekFrameCapture(bool forward) const;
  std::optional<Ack> popAck();
  // Counts the vehicle restarts seen; a consumer that sees it grow starts afresh.
  std::uint64_t vehicleRestarts() const;

  std::optional<link::Telemetry> telemetry() const;
  std::optional<link::VehicleDescription> description() const;
  std::optional<foxglove::CameraCalibration> calibration(bool forward) const;
  LinkHealth health() const;

  // Requests (any thread): each returns its request id; the acknowledgement arrives in
  // popAck().
  std::uint64_t takePilotRole();
  std::uint64_t releasePilotRole();
  std::uint64_t handOverPilotRole(const std::string& to_station);
  std::uint64_t sendSetting(const std::string& name, const std::string& value);
  std::uint64_t requestDescription();
  // The pilot's current set-point; sent at 20 Hz while fresh (see above).
  void setPilotSetPoint(const SetPoint& set_point);
  void clearPilotSetPoint();
  // One set-point, sent at once; for an application that paces its set-points itself (the
  // station's pilot input) instead of setPilotSetPoint(). Its acknowledgement is counted in
  // health() (set_points_accepted, ...); a refused one also arrives in popAck().
  void sendPilotSetPoint(const SetPoint& set_point);

  const std::string& stationName() const;
  static std::int64_t nowNs();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tankside::net
