#pragma once
// The vehicle's side of the link (net/PROTOCOL.md): publishes every stream with its envelope
// (per-topic sequence, capture and publish stamps), heartbeats and the vehicle's description;
// answers the request channel (pilot set-points, settings, the pilot role, clock probes),
// each request acknowledged with the time it was applied; and decides the thrust through
// VehicleControl, whose failsafe stops the vehicle when set-points stop arriving.
//
// Binds on loopback unless told otherwise. With a CURVE key pair every channel is encrypted
// and only stations whose public keys are in the allow-list get in (ZAP).
// publish*() and control() may be called from any thread.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include <google/protobuf/message.h>

#include "tankside/core/log/event_codec.h"
#include "tankside/core/model/sensor_event.h"
#include "tankside/link.pb.h"
#include "tankside/net/curve_keys.h"
#include "tankside/net/endpoint.h"
#include "tankside/net/vehicle_control.h"

namespace tankside::net {

struct VehicleServerOptions {
  Endpoint bind{"127.0.0.1", 5600};  // data on bind.port, requests on bind.port + 1
  std::string vehicle_name = "vehicle";
  double command_timeout_s = 0.5;    // link.command_timeout_s
  double role_expiry_s = 3.0;
  std::optional<CurveKeyPair> curve;      // the vehicle's key pair: CURVE on every channel
  std::set<std::string> allowed_stations; // public keys (Z85) allowed in, with curve
};

// Applies one vehicle setting (laser on/off, exposure...): empty string when applied,
// otherwise why not.
using SettingHandler = std::function<std::string(const std::string& name, const std::string& value)>;

class VehicleServer {
 public:
  // Binds both channels. Throws LinkError naming the endpoint and the reason (port in use,
  // address not available), std::invalid_argument for bad options.
  explicit VehicleServer(VehicleServerOptions options);
  ~VehicleServer();
  VehicleServer(const VehicleServer&) = delete;
  VehicleServer& operator=(const VehicleServer&) = delete;

  // One message on `topic`: the payload's schema is the message's type.
  void publish(const std::string& topic, const google::protobuf::Message& message, std::int64_t capture_ns);
  void publishSerialized(const std::string& topic, const std::string& schema, std::string payload,
                         std::int64_t capture_ns);
  // A sensor event as a mission log stores it (frames JPEG-encoded by `encoding`).
  void publishEvent(const core::SensorEvent& event, const core::log::ImageEncoding& encoding = {});
  // Replaces the description (published at once, every 2 s and on request) and the
  // calibrations that go with it.
  void setDescription(const link::VehicleDescription& description,
                      const std::vector<std::pair<std::string, std::string>>& calibrations = {});
  void setSettingHandler(SettingHandler handler);

  // The thrust to command now, and who is piloting.
  ControlOutput control();
  // Request and security counts ("requests", "requests_malformed", "zap_refused", ...).
  std::map<std::string, std::uint64_t> counters() const;
  // The vehicle clock (CLOCK_REALTIME, ns).
  static std::int64_t nowNs();
  std::uint64_t session() const;
  const VehicleServerOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tankside::net
