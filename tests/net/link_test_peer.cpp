// A second process for the link tests that speaks the wire protocol badly on purpose.
//   link_test_peer garbage-vehicle PORT HEADINGS
//     binds like a vehicle on 127.0.0.1:PORT, waits for a subscriber, then publishes HEADINGS
//     good headings (sequence 0..HEADINGS-1), each followed by one bad message of a rotating
//     kind, and heartbeats throughout; prints what it sent as JSON and keeps heartbeating
//     until SIGTERM.
//   link_test_peer garbage-requests PORT
//     sends bad requests to a vehicle's request channel on PORT + 1, then a set-point from a
//     station that does not hold the pilot role, and prints the replies as JSON.
#include <csignal>
#include <chrono>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "tankside/link.pb.h"
#include "tankside/net/link_protocol.h"
#include "tankside/net/wire_message.h"
#include "tankside/sensors.pb.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onSignal(int) { g_stop = 1; }

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void sendFrames(zmq::socket_t& s, const std::vector<std::string>& frames) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    s.send(zmq::buffer(frames[i]), i + 1 < frames.size() ? zmq::send_flags::sndmore : zmq::send_flags::none);
  }
}

tankside::net::WireMessage message(const std::string& topic, const google::protobuf::Message& payload,
                                   std::uint64_t sequence) {
  tankside::net::WireMessage m;
  m.topic = topic;
  m.protocol = tankside::net::kProtocolVersion;
  m.vehicle_session = 0x5eed;
  m.sequence = sequence;
  m.schema = payload.GetDescriptor()->full_name();
  m.capture_ns = nowNs();
  m.publish_ns = m.capture_ns;
  m.payload = payload.SerializeAsString();
  return m;
}

int garbageVehicle(int port, int headings) {
  zmq::context_t context(1);
  zmq::socket_t pub(context, zmq::socket_type::xpub);
  zmq::socket_t router(context, zmq::socket_type::router);
  pub.set(zmq::sockopt::linger, 0);
  pub.set(zmq::sockopt::sndhwm, 0);
  router.set(zmq::sockopt::linger, 0);
  pub.bind("tcp://127.0.0.1:" + std::to_string(port));
  router.bind("tcp://127.0.0.1:" + std::to_string(port + 1));
  std::uint64_t heartbeat_sequence = 0;
  auto heartbeat = [&] {
    tankside::link::Heartbeat hb;
    hb.set_send_ns(nowNs());
    hb.set_vehicle_name("garbage peer");
    sendFrames(pub, tankside::net::encodeWireMessage(message(tankside::net::kHeartbeatTopic, hb, heartbeat_sequence++)));
  };
  // Wait for a subscriber (XPUB hands the subscription up).
  while (!g_stop) {
    zmq::message_t sub;
    if (pub.recv(sub, zmq::recv_flags::dontwait)) break;
    heartbeat();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::map<std::string, int> sent;
  std::mt19937 random(7);
  auto last_heartbeat = std::chrono::steady_clock::now();
  for (int i = 0; i < headings && !g_stop; ++i) {
    tankside::Heading h;
    h.mutable_timestamp()->set_seconds(nowNs() / 1'000'000'000);
    h.set_heading_rad(0.001 * i);
    const tankside::net::WireMessage good = message("/compass/heading", h, static_cast<std::uint64_t>(i));
    sendFrames(pub, tankside::net::encodeWireMessage(good));
    std::vector<std::string> bad = tankside::net::encodeWireMessage(good);
    switch (i % 9) {
      case 0: bad.pop_back(); sent["frames"]++; break;
      case 1: bad[1] = bad[1].substr(0, bad[1].size() / 2) + "\xff\xff"; sent["envelope"]++; break;
      case 2: {
        auto m = good;
        m.protocol = 2;
        bad = tankside::net::encodeWireMessage(m);
        sent["version"]++;
        break;
      }
      case 3: {
        auto m = good;
        m.schema = "tankside.DoesNotExist";
        bad = tankside::net::encodeWireMessage(m);
        sent["schema"]++;
        break;
      }
      case 4: bad[2] = "\x0a\xff\xff\xff\xff\x0f"; sent["payload"]++; break;
      case 5: {  // a replay of an older heading: out of order
        if (i == 0) break;
        auto m = good;
        m.sequence = static_cast<std::uint64_t>(i - 1);
        bad = tankside::net::encodeWireMessage(m);
        sent["out_of_order"]++;
        break;
      }
      case 6: {  // noise where the envelope belongs, longer than an envelope may be
        std::string noise(600, '\0');
        for (char& c : noise) c = static_cast<char>(random());
        bad = {"/compass/heading", noise, noise};
        sent["oversized"]++;
        break;
      }
      case 7:
        if (i == 7) {
          bad[2] = std::string(tankside::net::kMaxPayloadBytes + 1024, 'x');
          sent["oversized"]++;
        } else {
          bad.push_back("extra");
          sent["frames"]++;
        }
        break;
      default: bad[0] = "not a topic"; sent["frames"]++; break;
    }
    sendFrames(pub, bad);
    if (std::chrono::steady_clock::now() - last_heartbeat > std::chrono::milliseconds(100)) {
      heartbeat();
      last_heartbeat = std::chrono::steady_clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::cout << nlohmann::json{{"headings", headings}, {"bad", sent}}.dump() << std::endl;
  while (!g_stop) {
    heartbeat();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return 0;
}

int garbageRequests(int port) {
  zmq::context_t context(1);
  zmq::socket_t dealer(context, zmq::socket_type::dealer);
  dealer.set(zmq::sockopt::linger, 0);
  dealer.set(zmq::sockopt::routing_id, "intruder");
  dealer.connect("tcp://127.0.0.1:" + std::to_string(port + 1));
  std::vector<std::vector<std::string>> requests;
  requests.push_back({"\xff\xfe\xfd random bytes"});
  requests.push_back({"two", "frames"});
  tankside::link::Request wrong_version;
  wrong_version.set_protocol(7);
  wrong_version.set_station("intruder");
  wrong_version.mutable_ping();
  requests.push_back({wrong_version.SerializeAsString()});
  tankside::link::Request nameless;
  nameless.set_protocol(tankside::net::kProtocolVersion);
  nameless.mutable_ping();
  requests.push_back({nameless.SerializeAsString()});
  tankside::link::Request set_point;
  set_point.set_protocol(tankside::net::kProtocolVersion);
  set_point.set_station("intruder");
  set_point.set_request_id(99);
  set_point.mutable_pilot()->set_surge(1.0);
  requests.push_back({set_point.SerializeAsString()});
  nlohmann::json replies = nlohmann::json::array();
  for (const auto& r : requests) sendFrames(dealer, r);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < until && replies.size() < 5) {
    zmq::pollitem_t item{dealer.handle(), 0, ZMQ_POLLIN, 0};
    zmq::poll(&item, 1, std::chrono::milliseconds(100));
    if ((item.revents & ZMQ_POLLIN) == 0) continue;
    zmq::message_t m;
    if (!dealer.recv(m)) continue;
    tankside::link::Reply reply;
    if (!reply.ParseFromArray(m.data(), static_cast<int>(m.size()))) continue;
    replies.push_back({{"id", reply.request_id()}, {"accepted", reply.accepted()}, {"reason", reply.reason()},
                       {"kind", reply.kind()}});
  }
  // Last, once the replies are in, since ZeroMQ drops the connection of a peer that sends
  // more than the vehicle's size limit.
  sendFrames(dealer, {std::string(100000, 'z')});
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::cout << nlohmann::json{{"replies", replies}}.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "garbage-vehicle" && argc == 4) return garbageVehicle(std::stoi(argv[2]), std::stoi(argv[3]));
    if (mode == "garbage-requests" && argc == 3) return garbageRequests(std::stoi(argv[2]));
  } catch (const std::exception& e) {
    std::cerr << "link_test_peer: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "usage: link_test_peer garbage-vehicle PORT HEADINGS | garbage-requests PORT\n";
  return 2;
}
