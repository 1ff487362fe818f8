#include "tankside/net/vehicle_server.h"

#include <atomic>
#include <chrono>
#include <mutex>
#include <random>
#include <thread>

#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "socket_security.h"
#include "tankside/core/logging/logger.h"
#include "tankside/net/link_error.h"
#include "tankside/net/link_protocol.h"
#include "tankside/net/wire_message.h"
#include "zap_handler.h"

namespace tankside::net {

namespace {

std::uint64_t randomSession() {
  std::random_device device;
  return (static_cast<std::uint64_t>(device()) << 32) ^ device() ^
         static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
}

std::int64_t secondsToNs(double s) { return static_cast<std::int64_t>(s * 1e9); }

}  // namespace

struct VehicleServer::Impl {
  VehicleServerOptions options;
  std::uint64_t session = randomSession();
  std::int64_t started_ns = nowNs();
  zmq::context_t context{1};
  std::unique_ptr<ZapHandler> zap;

  std::mutex pub_mutex;
  zmq::socket_t pub{context, zmq::socket_type::pub};
  std::map<std::string, std::uint64_t> sequences;  // guarded by pub_mutex

  zmq::socket_t router{context, zmq::socket_type::router};

  std::mutex state_mutex;
  VehicleControl control;                                   // guarded by state_mutex
  link::VehicleDescription description;                     // guarded by state_mutex
  std::vector<std::pair<std::string, std::string>> calibrations;  // guarded by state_mutex
  SettingHandler setting_handler;                           // guarded by state_mutex
  std::map<std::string, std::uint64_t> counters;            // guarded by state_mutex
  bool describe_now = true;                                 // guarded by state_mutex

  std::atomic<bool> stop{false};
  std::thread thread;

  explicit Impl(VehicleServerOptions o)
      : options(std::move(o)), control(options.command_timeout_s, options.role_expiry_s) {}

  void bindBoth() {
    Endpoint data = options.bind;
    Endpoint requests = options.bind;
    if (data.port > 65535 - kRequestPortOffset) {
      throw LinkError(data.toZmqAddress() + ": the request channel needs the next port, and there is none");
    }
    requests.port = static_cast<std::uint16_t>(data.port + kRequestPortOffset);
    if (options.curve) {
      if (options.allowed_stations.empty()) {
        throw std::invalid_argument("CURVE without an allow-list would refuse every station");
      }
      zap = std::make_unique<ZapHandler>(context, options.allowed_stations);
      makeCurveServer(pub, *options.curve);
      makeCurveServer(router, *options.curve);
    }
    for (zmq::socket_t* s : {&pub, &router}) s->set(zmq::sockopt::linger, 0);
    pub.set(zmq::sockopt::sndhwm, 200);
    router.set(zmq::sockopt::rcvhwm, 1000);
    router.set(zmq::sockopt::maxmsgsize, static_cast<std::int64_t>(kMaxRequestBytes));
    for (auto [socket, endpoint] : {std::pair{&pub, data}, std::pair{&router, requests}}) {
      try {
        socket->bind(endpoint.toZmqAddress());
      } catch (const zmq::error_t& e) {
        throw LinkError(endpoint.toZmqAddress() + ": cannot bind: " + e.what());
      }
    }
  }

  void send(const WireMessage& m) {
    const std::vector<std::string> frames = encodeWireMessage(m);
    try {
      pub.send(zmq::buffer(frames[0]), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
      pub.send(zmq::buffer(frames[1]), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
      pub.send(zmq::buffer(frames[2]), zmq::send_flags::dontwait);
    } catch (const zmq::error_t& e) {
      core::processLogger().logEvery("link.publish", std::chrono::seconds(1), core::LogLevel::kWarning, "link",
                                     std::string("publish on ") + m.topic + ": " + e.what());
    }
  }

  void publish(const std::string& topic, const std::string& schema, std::string payload, std::int64_t capture_ns) {
    WireMessage m;
    m.topic = topic;
    m.protocol = kProtocolVersion;
    m.vehicle_session = session;
    m.schema = schema;
    m.capture_ns = capture_ns;
    m.payload = std::move(payload);
    std::lock_guard lock(pub_mutex);
    m.sequence = sequences[topic]++;
    m.publish_ns = nowNs();
    send(m);
  }

  void publishDescription() {
    link::VehicleDescription d;
    std::vector<std::pair<std::string, std::string>> calib;
    {
      std::lock_guard lock(state_mutex);
      d = description;
      calib = calibrations;
      describe_now = false;
    }
    const std::int64_t now = nowNs();
    publish(kDescriptionTopic, d.GetDescriptor()->full_name(), d.SerializeAsString(), now);
    for (const auto& [topic, bytes] : calib) publish(topic, "foxglove.CameraCalibration", bytes, now);
  }

  void count(const std::string& name) {
    std::lock_guard lock(state_mutex);
    ++counters[name];
  }

  link::Reply handle(const link::Request& request, std::int64_t receive_ns) {
    link::Reply reply;
    reply.set_protocol(kProtocolVersion);
    reply.set_request_id(request.request_id());
    reply.set_receive_ns(receive_ns);
    std::lock_guard lock(state_mutex);
    const std::string& station = request.station();
    control.noteAlive(station, receive_ns);
    Decision decision{true, ""};
    switch (request.body_case()) {
      case link::Request::kPilot: {
        reply.set_kind("pilot");
        const auto& p = request.pilot();
        decision = control.setPoint(station, {p.surge(), p.sway(), p.yaw_rate()}, receive_ns);
        ++counters[decision.accepted ? "pilot_accepted" : "pilot_refused"];
        break;
      }
      case link::Request::kSetting: {
        reply.set_kind("setting");
        if (!control.holder().empty() && control.holder() != station) {
          // Only the pilot changes what the vehicle senses while someone pilots it.
          decision = {false, "the pilot role is held by '" + control.holder() + "', not '" + station +
                                 "': only the pilot changes settings"};
        } else if (!setting_handler) {
          decision = {false, "this vehicle has no settings"};
        } else {
          const std::string why = setting_handler(request.setting().name(), request.setting().value());
          decision = {why.empty(), why};
        }
        ++counters[decision.accepted ? "settings_accepted" : "settings_refused"];
        break;
      }
      case link::Request::kRole: {
        reply.set_kind("role");
        const auto& r = request.role();
        if (r.action() == link::RoleRequest::TAKE) {
          decision = control.take(station, receive_ns);
        } else if (r.action() == link::RoleRequest::RELEASE) {
          decision = control.release(station, receive_ns);
        } else if (r.action() == link::RoleRequest::HAND_OVER) {
          decision = control.handOver(station, r.to_station(), receive_ns);
        } else {
          decision = {false, "unknown role action " + std::to_string(r.action())};
        }
        if (decision.accepted) {
          core::processLogger().info("link", "pilot role: " + (control.holder().empty() ? std::string("nobody")
                                                                                       : control.holder()));
        }
        break;
      }
      case link::Request::kDescribe:
        reply.set_kind("describe");
        describe_now = true;
        break;
      case link::Request::kPing:
        reply.set_kind("ping");
        break;
      default:
        reply.set_kind("invalid");
        decision = {false, "request without a body"};
        break;
    }
    reply.set_accepted(decision.accepted);
    reply.set_reason(decision.reason);
    reply.set_applied_ns(nowNs());
    reply.set_pilot_station(control.holder());
    return reply;
  }

  void refuse(const zmq::message_t& routing, const std::string& why) {
    {
      std::lock_guard lock(state_mutex);
      ++counters["requests_malformed"];
    }
    core::processLogger().logEvery("link.request.malformed", std::chrono::seconds(1), core::LogLevel::kWarning,
                                   "link", "request refused: " + why);
    link::Reply reply;
    reply.set_protocol(kProtocolVersion);
    reply.set_accepted(false);
    reply.set_reason(why);
    reply.set_kind("invalid");
    reply.set_receive_ns(nowNs());
    reply.set_applied_ns(reply.receive_ns());
    reply.set_send_ns(reply.receive_ns());
    const std::string bytes = reply.SerializeAsString();
    router.send(zmq::buffer(routing.data(), routing.size()), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    router.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
  }

  bool serveOne() {
    std::vector<zmq::message_t> frames;
    if (!zmq::recv_multipart(router, std::back_inserter(frames), zmq::recv_flags::dontwait)) return false;
    const std::int64_t receive_ns = nowNs();
    count("requests");
    if (frames.size() != 2) {
      if (!frames.empty()) refuse(frames[0], std::to_string(frames.size() - 1) + " frames where one belongs");
      return true;
    }
    link::Request request;
    if (!request.ParseFromArray(frames[1].data(), static_cast<int>(frames[1].size()))) {
      refuse(frames[0], "request of " + std::to_string(frames[1].size()) + " bytes does not parse");
      return true;
    }
    if (request.protocol() != kProtocolVersion) {
      refuse(frames[0], "protocol " + std::to_string(request.protocol()) + ", this vehicle speaks " +
                            std::to_string(kProtocolVersion));
      return true;
    }
    if (request.station().empty() || request.station().size() > 64) {
      refuse(frames[0], "station name must have 1 to 64 characters");
      return true;
    }
    link::Reply reply = handle(request, receive_ns);
    reply.set_send_ns(nowNs());
    const std::string bytes = reply.SerializeAsString();
    router.send(zmq::buffer(frames[0].data(), frames[0].size()), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    router.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
    return true;
  }

  void run() {
    std::int64_t next_heartbeat = 0;
    std::int64_t next_description = 0;
    while (!stop) {
      try {
        zmq::pollitem_t item{router.handle(), 0, ZMQ_POLLIN, 0};
        zmq::poll(&item, 1, std::chrono::milliseconds(10));
        if ((item.revents & ZMQ_POLLIN) != 0) {
          for (int i = 0; i < 100 && serveOne(); ++i) {  // drain, but let heartbeats through
          }
        }
        const std::int64_t now = nowNs();
        if (now >= next_heartbeat) {
          link::Heartbeat hb;
          hb.set_send_ns(now);
          hb.set_vehicle_name(options.vehicle_name);
          hb.set_uptime_s(static_cast<double>(now - started_ns) * 1e-9);
          {
            std::lock_guard lock(state_mutex);
            hb.set_pilot_station(control.holder());
          }
          publish(kHeartbeatTopic, hb.GetDescriptor()->full_name(), hb.SerializeAsString(), now);
          next_heartbeat = now + secondsToNs(kHeartbeatPeriodS);
        }
        bool describe = false;
        {
          std::lock_guard lock(state_mutex);
          describe = describe_now;
        }
        if (describe || now >= next_description) {
          publishDescription();
          next_description = now + secondsToNs(kDescriptionPeriodS);
        }
      } catch (const zmq::error_t& e) {
        if (e.num() == ETERM) return;
        core::processLogger().logEvery("link.server", std::chrono::seconds(1), core::LogLevel::kError, "link",
                                       std::string("request channel: ") + e.what());
      } catch (const std::exception& e) {
        core::processLogger().logEvery("link.server", std::chrono::seconds(1), core::LogLevel::kError, "link",
                                       std::string("request channel: ") + e.what());
      }
    }
  }
};

VehicleServer::VehicleServer(VehicleServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  impl_->bindBoth();
  impl_->description.set_name(impl_->options.vehicle_name);
  impl_->description.set_command_timeout_s(impl_->options.command_timeout_s);
  impl_->thread = std::thread([this] { impl_->run(); });
}

VehicleServer::~VehicleServer() {
  impl_->stop = true;
  if (impl_->thread.joinable()) impl_->thread.join();
}

void VehicleServer::publish(const std::string& topic, const google::protobuf::Message& message,
                            std::int64_t capture_ns) {
  impl_->publish(topic, message.GetDescriptor()->full_name(), message.SerializeAsString(), capture_ns);
}

void VehicleServer::publishSerialized(const std::string& topic, const std::string& schema, std::string payload,
                                      std::int64_t capture_ns) {
  impl_->publish(topic, schema, std::move(payload), capture_ns);
}

void VehicleServer::publishEvent(const core::SensorEvent& event, const core::log::ImageEncoding& encoding) {
  core::log::EncodedEvent encoded = core::log::encodeEvent(event, encoding);
  impl_->publish(encoded.topic, encoded.descriptor->full_name(), std::move(encoded.data),
                 core::headerOf(event).capture.nanoseconds());
}

void VehicleServer::setDescription(const link::VehicleDescription& description,
                                   const std::vector<std::pair<std::string, std::string>>& calibrations) {
  {
    std::lock_guard lock(impl_->state_mutex);
    impl_->description = description;
    if (impl_->description.name().empty()) impl_->description.set_name(impl_->options.vehicle_name);
    impl_->description.set_command_timeout_s(impl_->options.command_timeout_s);
    impl_->calibrations = calibrations;
    impl_->describe_now = true;
  }
}

void VehicleServer::setSettingHandler(SettingHandler handler) {
  std::lock_guard lock(impl_->state_mutex);
  impl_->setting_handler = std::move(handler);
}

ControlOutput VehicleServer::control() {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->control.output(nowNs());
}

std::map<std::string, std::uint64_t> VehicleServer::counters() const {
  std::map<std::string, std::uint64_t> out;
  {
    std::lock_guard lock(impl_->state_mutex);
    out = impl_->counters;
  }
  if (impl_->zap) {
    out["zap_allowed"] = impl_->zap->allowed();
    out["zap_refused"] = impl_->zap->refused();
  }
  return out;
}

std::int64_t VehicleServer::nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::uint64_t VehicleServer::session() const { return impl_->session; }
const VehicleServerOptions& VehicleServer::options() const { return impl_->options; }

}  // namespace tankside::net
