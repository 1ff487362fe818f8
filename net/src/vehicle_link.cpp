#include "tankside/net/vehicle_link.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "socket_security.h"
#include "tankside/core/log/event_codec.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/logging/logger.h"
#include "tankside/net/link_protocol.h"

namespace tankside::net {

namespace {

namespace topics = core::log;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kSetPointFreshNs = 250 * kMs;

struct RawFrame {
  WireMessage message;
  std::int64_t arrival_ns = 0;
};

struct Outgoing {
  link::Request request;
  bool set_point = false;
  bool internal = false;  // the link's own request: its reply is not handed out
  std::int64_t first_try_ns = 0;  // when a send was first tried (0: not yet)
};

// A station's request (role, setting, description) that cannot go out yet, because the
// request channel is still connecting while the streams already arrive, is tried again for
// this long; set-points and the link's own pings are not (the next one replaces them).
constexpr double kRequestRetryS = 5.0;

}  // namespace

struct VehicleLink::Impl {
  VehicleLinkOptions options;
  std::string station;
  RawTap tap;

  zmq::context_t context{1};
  int wake_fd = -1;

  WakeSignal consumer_signal;
  BoundedQueue<core::SensorEvent> events;
  BoundedQueue<Ack> acks;
  LatestMailbox<core::ForwardFrame> forward{&consumer_signal};
  LatestMailbox<core::DownwardFrame> downward{&consumer_signal};
  WakeSignal raw_signal;
  LatestMailbox<RawFrame> raw_forward{&raw_signal};
  LatestMailbox<RawFrame> raw_downward{&raw_signal};

  std::mutex out_mutex;
  std::deque<Outgoing> outgoing;    // guarded by out_mutex
  std::uint64_t next_request_id = 1;  // guarded by out_mutex
  std::optional<SetPoint> current_set_point;  // guarded by out_mutex
  std::int64_t set_point_ns = 0;      // guarded by out_mutex

  mutable std::mutex state_mutex;  // everything below
  std::map<std::string, StreamHealth> streams;
  LinkHealth health;
  ClockOffsetEstimator clock;
  std::uint64_t session = 0;
  bool ever_connected = false;
  std::int64_t last_heartbeat_ns = 0;
  std::optional<link::Telemetry> telemetry;
  std::optional<link::VehicleDescription> description;
  std::optional<foxglove::CameraCalibration> forward_calibration;
  std::optional<foxglove::CameraCalibration> downward_calibration;
  struct Pending {
    std::int64_t t1;
    bool set_point;
    bool internal;
  };
  std::map<std::uint64_t, Pending> pending;
  std::int64_t last_set_point_ack_ns = 0;  // station clock; 0: none

  std::atomic<bool> stop{false};
  std::thread io_thread;
  std::thread decode_thread;

  explicit Impl(VehicleLinkOptions o)
      : options(std::move(o)),
        events(options.event_queue_capacity, &consumer_signal),
        acks(options.ack_queue_capacity, &consumer_signal) {
    station = options.station_name.empty() ? "station-" + std::to_string(::getpid()) : options.station_name;
    if (options.curve && !isCurveKey(options.vehicle_public_key)) {
      throw std::invalid_argument("CURVE needs the vehicle's public key (40 characters of Z85)");
    }
    health.endpoint = options.vehicle.toZmqAddress();
    wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (wake_fd < 0) throw std::runtime_error("cannot create the link's wake-up descriptor");
  }
  ~Impl() {
    if (wake_fd >= 0) ::close(wake_fd);
  }

  void wake() {
    const std::uint64_t one = 1;
    if (::write(wake_fd, &one, sizeof(one)) < 0) {
      // A full counter still wakes the thread; nothing is lost.
    }
  }

  void problem(const std::string& key, const std::string& text) {
    {
      std::lock_guard lock(state_mutex);
      health.last_problem = text;
    }
    core::processLogger().logEvery("link." + key, std::chrono::seconds(1), core::LogLevel::kWarning, "link",
                                   health.endpoint + ": " + text);
  }

  StreamHealth& streamFor(const std::string& topic) {
    auto it = streams.find(topic);
    if (it == streams.end()) it = streams.emplace(topic, StreamHealth(topic)).first;
    return it->second;
  }

  std::uint64_t enqueue(link::Request request, bool internal = false, bool set_point = false) {
    std::uint64_t id = 0;
    {
      std::lock_guard lock(out_mutex);
      id = next_request_id++;
      request.set_request_id(id);
      outgoing.push_back({std::move(request), set_point, internal});
    }
    wake();
    return id;
  }

  // True when the request went out (or was given up and counted unsent); false when it should
  // be tried again (see kRequestRetryS).
  bool sendRequest(zmq::socket_t& dealer, link::Request& request, bool set_point, bool internal,
                   std::int64_t first_try_ns = 0) {
    request.set_protocol(kProtocolVersion);
    request.set_station(station);
    request.set_send_ns(nowNs());
    const std::string bytes = request.SerializeAsString();
    bool sent = false;
    try {
      sent = dealer.send(zmq::buffer(bytes), zmq::send_flags::dontwait).has_value();
    } catch (const zmq::error_t& e) {
      problem("send", std::string("request not sent: ") + e.what());
    }
    const bool retry = !sent && !set_point && !internal && first_try_ns != 0 &&
                       static_cast<double>(nowNs() - first_try_ns) * 1e-9 < kRequestRetryS;
    std::lock_guard lock(state_mutex);
    if (sent) {
      ++health.requests_sent;
      if (set_point) ++health.set_points_sent;
      pending[request.request_id()] = {request.send_ns(), set_point, internal};
      while (pending.size() > 1000) pending.erase(pending.begin());
    } else if (!retry) {
      ++health.requests_unsent;
    }
    return !retry;
  }

  void onReply(const zmq::message_t& frame, std::int64_t arrival_ns) {
    link::Reply reply;
    if (frame.size() > kMaxRequestBytes ||
        !reply.ParseFromArray(frame.data(), static_cast<int>(frame.size())) ||
        reply.protocol() != kProtocolVersion) {
      {
        std::lock_guard lock(state_mutex);
        ++health.malformed;
        ++health.malformed_by_kind["reply"];
      }
      problem("reply", "a reply of " + std::to_string(frame.size()) + " bytes does not parse as protocol " +
                           std::to_string(kProtocolVersion));
      return;
    }
    Ack ack;
    ack.request_id = reply.request_id();
    ack.kind = reply.kind();
    ack.accepted = reply.accepted();
    ack.reason = reply.reason();
    ack.applied_ns = reply.applied_ns();
    ack.pilot_station = reply.pilot_station();
    bool set_point = false;
    bool internal = false;
    {
      std::lock_guard lock(state_mutex);
      const auto it = pending.find(reply.request_id());
      if (it != pending.end()) {
        ack.round_trip_ns = arrival_ns - it->second.t1;
        clock.addSample(it->second.t1, reply.receive_ns(), reply.send_ns(), arrival_ns);
        health.clock = clock.estimate();
        set_point = it->second.set_point;
        internal = it->second.internal;
        pending.erase(it);
      }
      if (set_point) {
        ++(ack.accepted ? health.set_points_accepted : health.set_points_refused);
        last_set_point_ack_ns = arrival_ns;
        health.last_set_point_round_trip_ms = static_cast<double>(ack.round_trip_ns) * 1e-6;
        health.last_set_point_accepted = ack.accepted;
        if (!ack.accepted) health.last_set_point_refusal = ack.reason;
      }
      health.pilot_station = reply.pilot_station();
      health.pilot_role_held = reply.pilot_station() == station;
    }
    if (internal || ack.kind == "ping" || (set_point && ack.accepted)) return;
    if (!acks.push(std::move(ack))) {
      std::lock_guard lock(state_mutex);
      health.ack_queue_overflows = acks.overflows();
    }
  }

  void onHeartbeat(const WireMessage& m, std::int64_t arrival_ns) {
    link::Heartbeat hb;
    if (!hb.ParseFromString(m.payload)) return;
    bool restored = false;
    {
      std::lock_guard lock(state_mutex);
      ++health.heartbeats;
      last_heartbeat_ns = arrival_ns;
      health.vehicle_name = hb.vehicle_name();
      health.pilot_station = hb.pilot_station();
      health.pilot_role_held = hb.pilot_station() == station;
      if (!health.connected) {
        health.connected = true;
        restored = true;
        if (ever_connected) ++health.reconnections;
        ever_connected = true;
      }
    }
    if (restored) {
      core::processLogger().info("link", health.endpoint + ": connected to '" + hb.vehicle_name() + "'");
      link::Request r;
      r.mutable_describe();
      enqueue(std::move(r), true);
    }
  }

  void onMessage(std::vector<std::string> frames, std::int64_t arrival_ns) {
    const std::string topic_hint = frames.empty() ? std::string() : frames[0].substr(0, kMaxTopicBytes);
    WireDecode decoded = decodeWireMessage(std::move(frames));
    if (!decoded.message) {
      {
        std::lock_guard lock(state_mutex);
        ++health.malformed;
        ++health.malformed_by_kind[decoded.kind];
        if (!topic_hint.empty() && topic_hint.front() == '/' && streams.count(topic_hint) != 0) {
          streams.at(topic_hint).onMalformed();
        }
      }
      problem("malformed", "dropped a malformed message: " + decoded.why);
      return;
    }
    WireMessage& m = *decoded.message;
    {
      std::lock_guard lock(state_mutex);
      if (m.vehicle_session != session) {
        if (session != 0) {
          ++health.vehicle_restarts;
          for (auto& [name, s] : streams) s.restartSequence();
          clock.reset();
          health.clock.reset();
          core::processLogger().warning("link", health.endpoint + ": the vehicle restarted");
        }
        session = m.vehicle_session;
      }
      const std::int64_t offset = health.clock ? health.clock->offset_ns : 0;
      const std::int64_t latency = arrival_ns - (m.capture_ns - offset);
      if (streamFor(m.topic).onMessage(m.sequence, arrival_ns, latency, m.payload.size()) ==
          StreamHealth::Verdict::kOutOfOrder) {
        ++health.malformed_by_kind["out_of_order"];
        health.last_problem = m.topic + ": message " + std::to_string(m.sequence) + " out of order, dropped";
        return;
      }
    }
    if (tap) tap(m, arrival_ns);

    const std::string& topic = m.topic;
    if (topic == kHeartbeatTopic) {
      onHeartbeat(m, arrival_ns);
    } else if (topic == kTelemetryTopic) {
      link::Telemetry t;
      if (t.ParseFromString(m.payload)) {
        std::lock_guard lock(state_mutex);
        telemetry = std::move(t);
      }
    } else if (topic == kDescriptionTopic) {
      link::VehicleDescription d;
      if (d.ParseFromString(m.payload)) {
        std::lock_guard lock(state_mutex);
        description = std::move(d);
      }
    } else if (topic == topics::kForwardCalibrationTopic || topic == topics::kDownwardCalibrationTopic) {
      foxglove::CameraCalibration c;
      if (c.ParseFromString(m.payload)) {
        std::lock_guard lock(state_mutex);
        (topic == topics::kForwardCalibrationTopic ? forward_calibration : downward_calibration) = std::move(c);
      }
    } else if (topic == topics::kForwardImageTopic || topic == topics::kDownwardImageTopic) {
      if (options.decode_frames) {
        auto& box = topic == topics::kForwardImageTopic ? raw_forward : raw_downward;
        box.put(RawFrame{std::move(m), arrival_ns});
      }
    } else if (options.deliver_events) {
      core::log::DecodedEvent event =
          core::log::decodeEvent(m.schema, m.topic, reinterpret_cast<const std::uint8_t*>(m.payload.data()),
                                 m.payload.size(), static_cast<std::uint64_t>(arrival_ns), m.sequence);
      if (event.event) {
        if (!events.push(std::move(*event.event))) {
          std::lock_guard lock(state_mutex);
          health.event_queue_overflows = events.overflows();
        }
      }
    }
  }

  void checkLiveness(std::int64_t now) {
    bool lost = false;
    {
      std::lock_guard lock(state_mutex);
      if (health.connected && now - last_heartbeat_ns > static_cast<std::int64_t>(kLinkLostAfterS * 1e9)) {
        health.connected = false;
        ++health.link_losses;
        health.pilot_role_held = false;
        lost = true;
      }
    }
    if (lost) {
      problem("lost", "link lost: no heartbeat for " + std::to_string(kLinkLostAfterS) + " s");
      consumer_signal.notify();
    }
  }

  void runIo() {
    zmq::socket_t sub(context, zmq::socket_type::sub);
    zmq::socket_t dealer(context, zmq::socket_type::dealer);
    Endpoint requests = options.vehicle;
    requests.port = static_cast<std::uint16_t>(options.vehicle.port + kRequestPortOffset);
    try {
      for (zmq::socket_t* s : {&sub, &dealer}) {
        s->set(zmq::sockopt::linger, 0);
        s->set(zmq::sockopt::reconnect_ivl, 100);
        s->set(zmq::sockopt::reconnect_ivl_max, 1000);
        if (options.curve) makeCurveClient(*s, *options.curve, options.vehicle_public_key);
      }
      sub.set(zmq::sockopt::rcvhwm, 2000);
      sub.set(zmq::sockopt::maxmsgsize, static_cast<std::int64_t>(kMaxPayloadBytes + 4096));
      sub.set(zmq::sockopt::subscribe, "");
      dealer.set(zmq::sockopt::immediate, true);
      dealer.set(zmq::sockopt::sndhwm, 100);
      dealer.set(zmq::sockopt::routing_id, station);
      sub.connect(options.vehicle.toZmqAddress());
      dealer.connect(requests.toZmqAddress());
    } catch (const zmq::error_t& e) {
      problem("connect", std::string("cannot connect: ") + e.what());
      return;
    }
    std::int64_t next_ping = 0;
    std::int64_t next_set_point = 0;
    const std::int64_t set_point_period = static_cast<std::int64_t>(1e9 / kPilotCommandRateHz);
    while (!stop) {
      try {
        zmq::pollitem_t items[3] = {{sub.handle(), 0, ZMQ_POLLIN, 0},
                                    {dealer.handle(), 0, ZMQ_POLLIN, 0},
                                    {nullptr, wake_fd, ZMQ_POLLIN, 0}};
        zmq::poll(items, 3, std::chrono::milliseconds(20));
        if ((items[0].revents & ZMQ_POLLIN) != 0) {
          for (int i = 0; i < 500; ++i) {
            std::vector<zmq::message_t> parts;
            if (!zmq::recv_multipart(sub, std::back_inserter(parts), zmq::recv_flags::dontwait)) break;
            const std::int64_t arrival = nowNs();
            std::vector<std::string> frames;
            frames.reserve(parts.size());
            for (auto& p : parts) frames.emplace_back(static_cast<const char*>(p.data()), p.size());
            onMessage(std::move(frames), arrival);
          }
        }
        if ((items[1].revents & ZMQ_POLLIN) != 0) {
          for (int i = 0; i < 500; ++i) {
            std::vector<zmq::message_t> parts;
            if (!zmq::recv_multipart(dealer, std::back_inserter(parts), zmq::recv_flags::dontwait)) break;
            const std::int64_t arrival = nowNs();
            if (parts.size() == 1) {
              onReply(parts[0], arrival);
            } else {
              std::lock_guard lock(state_mutex);
              ++health.malformed;
              ++health.malformed_by_kind["reply"];
            }
          }
        }
        if ((items[2].revents & ZMQ_POLLIN) != 0) {
          std::uint64_t count = 0;
          if (::read(wake_fd, &count, sizeof(count)) < 0) count = 0;
        }
        std::deque<Outgoing> to_send;
        std::optional<SetPoint> current;
        std::int64_t current_ns = 0;
        {
          std::lock_guard lock(out_mutex);
          to_send.swap(outgoing);
          current = current_set_point;
          current_ns = set_point_ns;
        }
        std::deque<Outgoing> again;
        for (Outgoing& o : to_send) {
          if (o.first_try_ns == 0) o.first_try_ns = nowNs();
          if (!sendRequest(dealer, o.request, o.set_point, o.internal, o.first_try_ns)) again.push_back(std::move(o));
        }
        if (!again.empty()) {
          // Ahead of anything queued meanwhile, in their own order.
          std::lock_guard lock(out_mutex);
          for (auto it = again.rbegin(); it != again.rend(); ++it) outgoing.push_front(std::move(*it));
        }
        const std::int64_t now = nowNs();
        if (now >= next_ping) {
          link::Request ping;
          ping.mutable_ping();
          {
            std::lock_guard lock(out_mutex);
            ping.set_request_id(next_request_id++);
          }
          sendRequest(dealer, ping, false, true);
          next_ping = now + static_cast<std::int64_t>(kPingPeriodS * 1e9);
        }
        bool held = false;
        {
          std::lock_guard lock(state_mutex);
          held = health.pilot_role_held;
        }
        if (current && held && now - current_ns <= kSetPointFreshNs && now >= next_set_point) {
          link::Request r;
          auto* p = r.mutable_pilot();
          p->mutable_timestamp()->set_seconds(now / 1'000'000'000);
          p->mutable_timestamp()->set_nanos(static_cast<std::int32_t>(now % 1'000'000'000));
          p->set_surge(current->surge);
          p->set_sway(current->sway);
          p->set_yaw_rate(current->yaw_rate);
          {
            std::lock_guard lock(out_mutex);
            r.set_request_id(next_request_id++);
          }
          sendRequest(dealer, r, true, false);
          next_set_point = now + set_point_period;
        }
        checkLiveness(now);
      } catch (const zmq::error_t& e) {
        if (e.num() == ETERM) return;
        problem("io", std::string("link: ") + e.what());
      }
    }
  }

  void runDecoder() {
    while (!stop) {
      const std::uint64_t seen = raw_signal.generation();
      bool any = false;
      for (bool is_forward : {true, false}) {
        std::optional<RawFrame> raw = (is_forward ? raw_forward : raw_downward).take();
        if (!raw) continue;
        any = true;
        const WireMessage& m = raw->message;
        core::log::DecodedEvent decoded =
            core::log::decodeEvent(m.schema, m.topic, reinterpret_cast<const std::uint8_t*>(m.payload.data()),
                                   m.payload.size(), static_cast<std::uint64_t>(raw->arrival_ns), m.sequence);
        if (!decoded.event) {
          {
            std::lock_guard lock(state_mutex);
            ++health.malformed;
            ++health.malformed_by_kind["image"];
            streamFor(m.topic).onMalformed();
          }
          problem("image", m.topic + ": frame " + std::to_string(m.sequence) + " not decoded: " + decoded.why);
          continue;
        }
        if (auto* f = std::get_if<core::ForwardFrame>(&*decoded.event)) {
          forward.put(std::move(*f));
        } else if (auto* d = std::get_if<core::DownwardFrame>(&*decoded.event)) {
          downward.put(std::move(*d));
        }
      }
      if (!any) raw_signal.waitChanged(seen, std::chrono::milliseconds(50));
    }
  }
};

VehicleLink::VehicleLink(VehicleLinkOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

VehicleLink::~VehicleLink() { stop(); }

void VehicleLink::setRawTap(RawTap tap) { impl_->tap = std::move(tap); }

void VehicleLink::start() {
  if (impl_->io_thread.joinable()) return;
  impl_->stop = false;
  impl_->io_thread = std::thread([this] { impl_->runIo(); });
  if (impl_->options.decode_frames) impl_->decode_thread = std::thread([this] { impl_->runDecoder(); });
}

void VehicleLink::stop() {
  impl_->stop = true;
  impl_->wake();
  impl_->raw_signal.notify();
  if (impl_->io_thread.joinable()) impl_->io_thread.join();
  if (impl_->decode_thread.joinable()) impl_->decode_thread.join();
}

WakeSignal& VehicleLink::signal() { return impl_->consumer_signal; }

std::optional<core::SensorEvent> VehicleLink::popEvent() { return impl_->events.pop(); }

std::optional<core::Stamp> VehicleLink::peekEventCapture() const {
  return impl_->events.peek([](const core::SensorEvent* e) -> std::optional<core::Stamp> {
    if (e == nullptr) return std::nullopt;
    return core::headerOf(*e).capture;
  });
}

std::optional<core::ForwardFrame> VehicleLink::takeForwardFrame() { return impl_->forward.take(); }
std::optional<core::DownwardFrame> VehicleLink::takeDownwardFrame() { return impl_->downward.take(); }

std::optional<core::Stamp> VehicleLink::peekFrameCapture(bool forward) const {
  if (forward) {
    return impl_->forward.peek([](const std::optional<core::ForwardFrame>& f) -> std::optional<core::Stamp> {
      if (!f) return std::nullopt;
      return f->header.capture;
    });
  }
  return impl_->downward.peek([](const std::optional<core::DownwardFrame>& f) -> std::optional<core::Stamp> {
    if (!f) return std::nullopt;
    return f->header.capture;
  });
}

std::optional<Ack> VehicleLink::popAck() { return impl_->acks.pop(); }

std::uint64_t VehicleLink::vehicleRestarts() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->health.vehicle_restarts;
}

std::optional<link::Telemetry> VehicleLink::telemetry() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->telemetry;
}

std::optional<link::VehicleDescription> VehicleLink::description() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->description;
}

std::optional<foxglove::CameraCalibration> VehicleLink::calibration(bool forward) const {
  std::lock_guard lock(impl_->state_mutex);
  return forward ? impl_->forward_calibration : impl_->downward_calibration;
}

LinkHealth VehicleLink::health() const {
  const std::int64_t now = nowNs();
  std::lock_guard lock(impl_->state_mutex);
  LinkHealth h = impl_->health;
  if (impl_->health.heartbeats > 0) h.heartbeat_age_s = static_cast<double>(now - impl_->last_heartbeat_ns) * 1e-9;
  if (impl_->last_set_point_ack_ns != 0) {
    h.last_set_point_ack_age_s = static_cast<double>(now - impl_->last_set_point_ack_ns) * 1e-9;
  }
  h.event_queue_overflows = impl_->events.overflows();
  h.ack_queue_overflows = impl_->acks.overflows();
  for (const auto& [topic, stream] : impl_->streams) {
    StreamStats s = stream.snapshot(now);
    if (topic == topics::kForwardImageTopic) s.dropped += impl_->raw_forward.dropped() + impl_->forward.dropped();
    if (topic == topics::kDownwardImageTopic) {
      s.dropped += impl_->raw_downward.dropped() + impl_->downward.dropped();
    }
    h.frames_dropped += s.dropped;
    h.streams.push_back(std::move(s));
  }
  return h;
}

std::uint64_t VehicleLink::takePilotRole() {
  link::Request r;
  r.mutable_role()->set_action(link::RoleRequest::TAKE);
  return impl_->enqueue(std::move(r));
}

std::uint64_t VehicleLink::releasePilotRole() {
  clearPilotSetPoint();
  link::Request r;
  r.mutable_role()->set_action(link::RoleRequest::RELEASE);
  return impl_->enqueue(std::move(r));
}

std::uint64_t VehicleLink::handOverPilotRole(const std::string& to_station) {
  clearPilotSetPoint();
  link::Request r;
  r.mutable_role()->set_action(link::RoleRequest::HAND_OVER);
  r.mutable_role()->set_to_station(to_station);
  return impl_->enqueue(std::move(r));
}

std::uint64_t VehicleLink::sendSetting(const std::string& name, const std::string& value) {
  link::Request r;
  r.mutable_setting()->set_name(name);
  r.mutable_setting()->set_value(value);
  return impl_->enqueue(std::move(r));
}

std::uint64_t VehicleLink::requestDescription() {
  link::Request r;
  r.mutable_describe();
  return impl_->enqueue(std::move(r));
}

void VehicleLink::setPilotSetPoint(const SetPoint& set_point) {
  {
    std::lock_guard lock(impl_->out_mutex);
    impl_->current_set_point = set_point;
    impl_->set_point_ns = nowNs();
  }
  impl_->wake();
}

void VehicleLink::sendPilotSetPoint(const SetPoint& set_point) {
  const std::int64_t now = nowNs();
  link::Request r;
  auto* p = r.mutable_pilot();
  p->mutable_timestamp()->set_seconds(now / 1'000'000'000);
  p->mutable_timestamp()->set_nanos(static_cast<std::int32_t>(now % 1'000'000'000));
  p->set_surge(set_point.surge);
  p->set_sway(set_point.sway);
  p->set_yaw_rate(set_point.yaw_rate);
  impl_->enqueue(std::move(r), false, true);
}

void VehicleLink::clearPilotSetPoint() {
  std::lock_guard lock(impl_->out_mutex);
  impl_->current_set_point.reset();
}

const std::string& VehicleLink::stationName() const { return impl_->station; }

std::int64_t VehicleLink::nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace tankside::net
