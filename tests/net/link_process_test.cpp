// The link between real processes on loopback: tankside-cli vehicle, pilot and record, and a
// peer that sends garbage, against a station (VehicleLink) in this process. Timeouts for
// things that happen "eventually" are generous (a loaded two-core machine); the one figure
// asserted here is the failsafe's, on the vehicle's own telemetry.
#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/net/link_protocol.h"
#include "tankside/net/link_recorder.h"
#include "tankside/net/link_statistics.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/operator.pb.h"
#include "tankside/net/vehicle_link.h"
#include "tankside/net/vehicle_link_source.h"
#include "telemetry_checks.h"
#include "test_output.h"

namespace tankside::net {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using tankside::testing::ChildProcess;
using tankside::testing::eventually;

fs::path dirFor(const std::string& name) {
  const fs::path dir = tankside::testing::testOutputDirectory() / ("link_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string endpoint(int port) { return "127.0.0.1:" + std::to_string(port); }

VehicleLinkOptions stationAt(int port, const std::string& name) {
  VehicleLinkOptions o;
  o.vehicle = {"127.0.0.1", static_cast<std::uint16_t>(port)};
  o.station_name = name;
  return o;
}

// A lighter simulator than the default (320x240 cameras, a coarser floor) at the full rates,
// so that several processes keep real time on a loaded two-core machine.
std::vector<std::string> lightSim() {
  std::vector<std::string> args;
  for (const char* s : {"sim.floor.texel_m=0.004", "sim.forward.width_px=320", "sim.forward.height_px=240",
                        "sim.forward.cx_px=160", "sim.forward.cy_px=120", "sim.forward.fx_px=281",
                        "sim.forward.fy_px=280", "sim.downward.width_px=320", "sim.downward.height_px=240",
                        "sim.downward.focal_px=200"}) {
    args.push_back("--set");
    args.push_back(s);
  }
  return args;
}

std::unique_ptr<ChildProcess> simVehicle(int port, const fs::path& dir, const std::string& tag,
                                         std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"vehicle", "--sim", "--bind", endpoint(port), "--exit-after", "60"};
  for (const std::string& a : lightSim()) args.push_back(a);
  args.insert(args.end(), extra.begin(), extra.end());
  return std::make_unique<ChildProcess>(tankside::testing::tanksideCliPath(), args, dir / tag);
}

// The acknowledgement of request `id` (others are skipped).
std::optional<Ack> ackOf(VehicleLink& link, std::uint64_t id) {
  std::optional<Ack> found;
  eventually(
      [&] {
        while (auto a = link.popAck()) {
          if (a->request_id == id) found = a;
        }
        return found.has_value();
      },
      10s);
  return found;
}

// Messages the station has accepted on `topic` so far (0 before the first).
std::uint64_t receivedOn(const LinkHealth& health, const std::string& topic) {
  for (const StreamStats& s : health.streams) {
    if (s.topic == topic) return s.received;
  }
  return 0;
}

std::string peerPath() { return std::string(TANKSIDE_BINARY_DIR) + "/tests/link_test_peer"; }

TEST(LinkProcesses, SimulatedVehicleStreamsEveryKindToTheStation) {
  const fs::path dir = dirFor("streams");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  VehicleLink link(stationAt(port, "watcher"));
  link.start();
  ASSERT_TRUE(eventually([&] { return link.health().connected; }, 20s)) << vehicle->err();
  int forward = 0, downward = 0, headings = 0, truth = 0;
  cv::Size size;
  ASSERT_TRUE(eventually(
      [&] {
        if (auto f = link.takeForwardFrame()) {
          ++forward;
          size = f->image_bgr.size();
        }
        if (link.takeDownwardFrame()) ++downward;
        while (auto e = link.popEvent()) {
          if (std::holds_alternative<core::HeadingMeasurement>(*e)) ++headings;
          if (std::holds_alternative<core::GroundTruthPose>(*e)) ++truth;
        }
        return forward >= 5 && downward >= 5 && headings >= 5 && truth >= 5 && link.description() &&
               link.calibration(true) && link.calibration(false) && link.telemetry();
      },
      20s));
  EXPECT_EQ(size, cv::Size(320, 240));
  EXPECT_EQ(link.description()->kind(), "simulation");
  EXPECT_TRUE(link.description()->has_start());
  EXPECT_EQ(link.telemetry()->control(), "route");
  EXPECT_DOUBLE_EQ(link.description()->command_timeout_s(), 0.5);
  const LinkHealth h = link.health();
  ASSERT_TRUE(h.clock);
  // One machine, one clock: the estimate's bound must hold the true offset, 0.
  EXPECT_LE(std::abs(h.clock->offset_ns), h.clock->uncertainty_ns);
  EXPECT_EQ(h.malformed, 0u);
  EXPECT_EQ(h.event_queue_overflows, 0u);
  bool saw_heading_stream = false;
  for (const auto& s : h.streams) {
    if (s.topic == core::log::kHeadingTopic) {
      saw_heading_stream = true;
      EXPECT_EQ(s.gaps, 0u);
      EXPECT_GT(s.rate_hz, 0.0);
    }
  }
  EXPECT_TRUE(saw_heading_stream);
  vehicle->signal(SIGTERM);
  const auto code = vehicle->wait(10s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0) << vehicle->err();
  const auto summary = nlohmann::json::parse(vehicle->out());
  EXPECT_GT(summary["published"]["forward_frame"].get<int>(), 0);
}

TEST(LinkProcesses, StationBeforeVehicleAndAVehicleRestartBothReconnect) {
  const fs::path dir = dirFor("reconnect");
  const int port = tankside::testing::freePortPair();
  VehicleLink link(stationAt(port, "early"));
  link.start();
  std::this_thread::sleep_for(500ms);
  EXPECT_FALSE(link.health().connected);
  EXPECT_EQ(link.health().heartbeats, 0u);
  auto vehicle = simVehicle(port, dir, "first");
  ASSERT_TRUE(eventually([&] { return link.health().connected && link.takeForwardFrame().has_value(); }, 20s))
      << vehicle->err();
  vehicle->signal(SIGKILL);
  vehicle->wait(10s);
  ASSERT_TRUE(eventually([&] { return !link.health().connected; }, 10s));
  EXPECT_EQ(link.health().link_losses, 1u);
  auto again = simVehicle(port, dir, "second");
  ASSERT_TRUE(eventually([&] { return link.health().connected; }, 20s)) << again->err();
  while (link.takeForwardFrame()) {
  }
  EXPECT_TRUE(eventually([&] { return link.takeForwardFrame().has_value(); }, 20s));
  const LinkHealth h = link.health();
  EXPECT_EQ(h.vehicle_restarts, 1u);
  // At least the one reconnection after the kill; a vehicle slow to start (a loaded machine,
  // a sanitized build) may miss its heartbeats and be lost and found again, but every loss
  // must have been followed by a reconnection.
  EXPECT_GE(h.reconnections, 1u);
  EXPECT_EQ(h.reconnections, h.link_losses);
  // The new vehicle's sequences begin at 0 again: no gap, no out-of-order counted for it.
  for (const auto& s : h.streams) EXPECT_EQ(s.out_of_order, 0u) << s.topic;
}

TEST(LinkProcesses, KilledPilotStationMeansZeroThrustWithinTheFailsafeBound) {
  const fs::path dir = dirFor("failsafe");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  std::mutex mutex;
  std::vector<link::Telemetry> telemetry;
  VehicleLink watcher(stationAt(port, "watcher"));
  watcher.setRawTap([&](const WireMessage& m, std::int64_t) {
    if (m.topic != kTelemetryTopic) return;
    link::Telemetry t;
    if (!t.ParseFromString(m.payload)) return;
    std::lock_guard lock(mutex);
    telemetry.push_back(t);
  });
  watcher.start();
  ASSERT_TRUE(eventually([&] { return watcher.health().connected; }, 20s)) << vehicle->err();
  ChildProcess pilot(tankside::testing::tanksideCliPath(),
                     {"pilot", "--connect", endpoint(port), "--name", "doomed", "--surge", "0.8", "--duration",
                      "60", "--keep"},
                     dir / "pilot");
  ASSERT_TRUE(eventually(
      [&] {
        const auto t = watcher.telemetry();
        return t && t->control() == "pilot" && t->surge() == 0.8 && t->pilot_station() == "doomed";
      },
      20s))
      << pilot.err();
  std::this_thread::sleep_for(300ms);  // set-points flowing
  const std::int64_t killed_ns = VehicleLink::nowNs();
  pilot.signal(SIGKILL);
  ASSERT_TRUE(eventually([&] { return watcher.telemetry() && watcher.telemetry()->surge() == 0.0; }, 10s));
  std::optional<link::Telemetry> first_zero;
  {
    std::lock_guard lock(mutex);
    first_zero = tankside::testing::firstZeroThrustSince(telemetry, killed_ns);
  }
  ASSERT_TRUE(first_zero);
  EXPECT_EQ(first_zero->control(), "failsafe");
  const double stop_after_s = static_cast<double>(first_zero->timestamp_ns() - killed_ns) * 1e-9;
  // The bound: the 0.5 s command timeout and 0.1 s for the vehicle's control loop to act and
  // report. A sanitized vehicle runs that loop several times slower (0.84 s measured at a
  // load of 6 on two cores): there 0.5 s is allowed.
#ifdef TANKSIDE_TEST_SANITIZED
  constexpr double kFailsafeBoundS = 1.0;
#else
  constexpr double kFailsafeBoundS = 0.6;
#endif
  EXPECT_LE(stop_after_s, kFailsafeBoundS)
      << "the vehicle commanded zero thrust " << stop_after_s << " s after the kill";
  RecordProperty("zero_thrust_after_kill_s", std::to_string(stop_after_s));
}

TEST(LinkProcesses, OneStationPilotsAndTheOthersAreRefusedWithTheReason) {
  const fs::path dir = dirFor("role");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  VehicleLink second(stationAt(port, "second"));
  second.start();
  ASSERT_TRUE(eventually([&] { return second.health().connected; }, 20s)) << vehicle->err();
  ChildProcess pilot(tankside::testing::tanksideCliPath(),
                     {"pilot", "--connect", endpoint(port), "--name", "first", "--surge", "0.3", "--duration", "4",
                      "--hand-over-to", "second"},
                     dir / "pilot");
  ASSERT_TRUE(eventually([&] { return second.health().pilot_station == "first"; }, 20s)) << pilot.err();
  const std::uint64_t id = second.takePilotRole();
  const std::optional<Ack> ack = ackOf(second, id);
  ASSERT_TRUE(ack);
  EXPECT_FALSE(ack->accepted);
  EXPECT_NE(ack->reason.find("held by 'first'"), std::string::npos) << ack->reason;
  // A station that does not hold the role, sending set-points anyway, is refused too.
  ChildProcess intruder(peerPath(), {"garbage-requests", std::to_string(port)}, dir / "intruder");
  ASSERT_TRUE(intruder.wait(20s));
  const auto replies = nlohmann::json::parse(intruder.out())["replies"];
  bool refused_set_point = false;
  for (const auto& r : replies) {
    if (r["id"] == 99) {
      refused_set_point = !r["accepted"].get<bool>() &&
                          r["reason"].get<std::string>().find("held by 'first'") != std::string::npos;
    }
  }
  EXPECT_TRUE(refused_set_point) << intruder.out();
  // The explicit hand-over makes the second station the pilot.
  ASSERT_TRUE(pilot.wait(30s));
  EXPECT_TRUE(eventually([&] { return second.health().pilot_role_held; }, 10s));
  const auto summary = nlohmann::json::parse(pilot.out());
  EXPECT_TRUE(summary["handed_over"].get<bool>()) << pilot.out();
  second.setPilotSetPoint({0.0, 0.0, 0.2});
  EXPECT_TRUE(eventually(
      [&] {
        second.setPilotSetPoint({0.0, 0.0, 0.2});
        const auto t = second.telemetry();
        return t && t->pilot_station() == "second" && t->yaw_rate() == 0.2;
      },
      10s));
}

TEST(LinkProcesses, GarbageFromASecondProcessIsCountedAndDroppedAndNothingElseIsLost) {
  const fs::path dir = dirFor("garbage");
  const int port = tankside::testing::freePortPair();
  constexpr int kHeadings = 300;
  ChildProcess peer(peerPath(), {"garbage-vehicle", std::to_string(port), std::to_string(kHeadings)}, dir / "peer");
  VehicleLink link(stationAt(port, "target"));
  link.start();
  std::vector<double> headings;
  ASSERT_TRUE(eventually(
      [&] {
        while (auto e = link.popEvent()) {
          if (const auto* h = std::get_if<core::HeadingMeasurement>(&*e)) headings.push_back(h->heading_rad);
        }
        return static_cast<int>(headings.size()) >= kHeadings;
      },
      30s))
      << headings.size() << " headings; " << peer.err();
  ASSERT_EQ(static_cast<int>(headings.size()), kHeadings);
  for (int i = 0; i < kHeadings; ++i) ASSERT_DOUBLE_EQ(headings[static_cast<std::size_t>(i)], 0.001 * i);
  ASSERT_TRUE(eventually([&] { return !peer.out().empty(); }, 10s));
  const auto sent = nlohmann::json::parse(peer.out())["bad"];
  const LinkHealth h = link.health();
  EXPECT_TRUE(h.connected);
  int bad_total = 0;
  for (const auto& [kind, n] : sent.items()) bad_total += n.get<int>();
  EXPECT_EQ(static_cast<int>(h.malformed) + static_cast<int>(h.malformed_by_kind.count("out_of_order")
                                                                  ? h.malformed_by_kind.at("out_of_order")
                                                                  : 0),
            bad_total)
      << peer.out();
  for (const auto& [kind, n] : sent.items()) {
    ASSERT_TRUE(h.malformed_by_kind.count(kind)) << kind;
    EXPECT_EQ(h.malformed_by_kind.at(kind), n.get<std::uint64_t>()) << kind;
  }
  for (const auto& s : h.streams) {
    if (s.topic == core::log::kHeadingTopic) {
      EXPECT_EQ(s.gaps, 0u);
      EXPECT_EQ(s.received, static_cast<std::uint64_t>(kHeadings));
    }
  }
  peer.signal(SIGTERM);
}

TEST(LinkProcesses, GarbageRequestsLeaveTheVehicleServing) {
  const fs::path dir = dirFor("garbage_requests");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  VehicleLink link(stationAt(port, "honest"));
  link.start();
  ASSERT_TRUE(eventually([&] { return link.health().connected; }, 20s)) << vehicle->err();
  ChildProcess peer(peerPath(), {"garbage-requests", std::to_string(port)}, dir / "peer");
  ASSERT_TRUE(peer.wait(20s));
  const auto replies = nlohmann::json::parse(peer.out())["replies"];
  EXPECT_GE(replies.size(), 4u) << peer.out();
  for (const auto& r : replies) EXPECT_FALSE(r["accepted"].get<bool>()) << r.dump();
  const std::uint64_t id = link.takePilotRole();
  const std::optional<Ack> ack = ackOf(link, id);
  ASSERT_TRUE(ack);
  EXPECT_TRUE(ack->accepted) << ack->reason;
  EXPECT_TRUE(eventually(
      [&] {
        const auto t = link.telemetry();
        return t && t->counters().count("requests_malformed") && t->counters().at("requests_malformed") >= 4;
      },
      10s));
  EXPECT_TRUE(link.health().connected);
}

TEST(LinkProcesses, AStalledConsumerLosesFramesButNoHeadings) {
  const fs::path dir = dirFor("stall");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  VehicleLinkSource source(stationAt(port, "slow"));
  ASSERT_TRUE(eventually([&] { return source.link().health().connected; }, 20s)) << vehicle->err();
  std::vector<std::uint64_t> heading_sequences;
  auto drain = [&](std::chrono::milliseconds for_how_long) {
    const auto until = std::chrono::steady_clock::now() + for_how_long;
    while (std::chrono::steady_clock::now() < until) {
      const core::SourceItem item = source.next(50ms);
      if (item.kind == core::SourceItem::Kind::kEvent) {
        if (const auto* h = std::get_if<core::HeadingMeasurement>(&*item.event)) {
          heading_sequences.push_back(h->header.sequence);
        }
      }
    }
  };
  drain(1500ms);
  ASSERT_FALSE(heading_sequences.empty());
  const std::uint64_t dropped_before = source.status().dropped_frames;
  std::this_thread::sleep_for(2s);  // the consumer stalls
  drain(1500ms);
  const core::SourceStatus status = source.status();
  EXPECT_GT(status.dropped_frames, dropped_before);
  EXPECT_EQ(status.queue_overflows, 0u);
  for (std::size_t i = 1; i < heading_sequences.size(); ++i) {
    ASSERT_EQ(heading_sequences[i], heading_sequences[i - 1] + 1) << "a heading was lost at " << i;
  }
  EXPECT_GT(heading_sequences.size(), 40u);  // 20 Hz over the 5 s
  const core::SourceDescription d = source.describe();
  EXPECT_EQ(d.kind, "vehicle_link");
  EXPECT_TRUE(d.live);
  EXPECT_TRUE(d.forward_camera);
  EXPECT_TRUE(d.initial_pose);
  EXPECT_FALSE(d.outline_m.empty());
}

TEST(LinkProcesses, CurveVehicleRefusesStationsWithoutAnAllowedKey) {
  const fs::path dir = dirFor("curve");
  fs::create_directories(dir / "allowed");
  const std::string cli = tankside::testing::tanksideCliPath();
  for (const std::string& name : {std::string("vehicle"), std::string("allowed/station"), std::string("intruder")}) {
    ChildProcess keygen(cli, {"keygen", (dir / name).string()}, dir / ("keygen_" + fs::path(name).filename().string()));
    ASSERT_EQ(keygen.wait(20s).value_or(-1), 0) << keygen.err();
  }
  fs::rename(dir / "allowed/station_secret", dir / "station_secret");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle",
                            {"--curve-secret", (dir / "vehicle_secret").string(), "--allow", (dir / "allowed").string()});
  const CurveCertificate vehicle_cert = readCertificate(dir / "vehicle");
  auto keyed = [&](const std::string& secret, const std::string& name) {
    VehicleLinkOptions o = stationAt(port, name);
    const CurveCertificate c = readCertificate(dir / secret);
    o.curve = CurveKeyPair{c.public_key, *c.secret_key};
    o.vehicle_public_key = vehicle_cert.public_key;
    return o;
  };
  VehicleLink allowed(keyed("station_secret", "allowed"));
  VehicleLink intruder(keyed("intruder_secret", "intruder"));
  VehicleLink plain(stationAt(port, "plain"));
  for (VehicleLink* l : {&allowed, &intruder, &plain}) l->start();
  ASSERT_TRUE(eventually([&] { return allowed.health().connected && allowed.takeForwardFrame().has_value(); }, 20s))
      << vehicle->err();
  const std::uint64_t intruder_take = intruder.takePilotRole();
  const std::uint64_t plain_take = plain.takePilotRole();
  std::this_thread::sleep_for(2s);
  for (VehicleLink* l : {&intruder, &plain}) {
    const LinkHealth h = l->health();
    EXPECT_EQ(h.heartbeats, 0u) << l->stationName();
    EXPECT_TRUE(h.streams.empty()) << l->stationName();
    EXPECT_FALSE(l->takeForwardFrame()) << l->stationName();
    EXPECT_FALSE(l->popAck()) << l->stationName();
  }
  EXPECT_GT(intruder_take + plain_take, 0u);
  EXPECT_TRUE(allowed.telemetry().has_value());
  EXPECT_TRUE(eventually(
      [&] {
        const auto t = allowed.telemetry();
        return t && t->counters().count("zap_refused") && t->counters().at("zap_refused") > 0;
      },
      10s));
  // The allowed station can pilot.
  const std::uint64_t take = allowed.takePilotRole();
  const std::optional<Ack> ack = ackOf(allowed, take);
  ASSERT_TRUE(ack);
  EXPECT_TRUE(ack->accepted);
}

TEST(LinkProcesses, BadEndpointsAndAbsentVehiclesAreNamedWithTheReason) {
  const fs::path dir = dirFor("endpoints");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  VehicleLink link(stationAt(port, "probe"));
  link.start();
  ASSERT_TRUE(eventually([&] { return link.health().connected; }, 20s)) << vehicle->err();
  const std::string cli = tankside::testing::tanksideCliPath();
  ChildProcess second(cli, {"vehicle", "--sim", "--bind", endpoint(port)}, dir / "second");
  ASSERT_EQ(second.wait(30s).value_or(-1), 1);
  EXPECT_NE(second.err().find("tcp://127.0.0.1:" + std::to_string(port) + ": cannot bind"), std::string::npos)
      << second.err();
  const int empty = tankside::testing::freePortPair();
  ChildProcess nobody(cli, {"record", "--connect", endpoint(empty), "--out", (dir / "x.mcap").string(), "--wait", "1"},
                      dir / "nobody");
  ASSERT_EQ(nobody.wait(30s).value_or(-1), 1);
  EXPECT_NE(nobody.err().find("tcp://127.0.0.1:" + std::to_string(empty) + ": no vehicle answered within 1 s"),
            std::string::npos)
      << nobody.err();
  ChildProcess typo(cli, {"pilot", "--connect", "127.0.0.1:99999"}, dir / "typo");
  ASSERT_EQ(typo.wait(30s).value_or(-1), 1);
  EXPECT_NE(typo.err().find("port '99999'"), std::string::npos) << typo.err();
  EXPECT_TRUE(link.health().connected);  // the first vehicle serves on
}

TEST(LinkProcesses, RecordWritesALogThatReadsWholeWithBothCameras) {
  const fs::path dir = dirFor("record");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  const fs::path log = dir / "live.mcap";
  ChildProcess recorder(tankside::testing::tanksideCliPath(),
                        {"record", "--connect", endpoint(port), "--out", log.string(), "--duration", "60"},
                        dir / "record");
  ASSERT_TRUE(eventually([&] { return recorder.err().find("recording") != std::string::npos; }, 30s))
      << recorder.err();
  // The recording runs until a watcher on the same streams has seen 40 frames of each camera,
  // 30 headings and 15 telemetry messages (and for 3 s at least): counts, so a slow vehicle
  // makes it longer, not fail.
  VehicleLinkOptions watching = stationAt(port, "watcher");
  watching.decode_frames = false;
  watching.deliver_events = false;
  VehicleLink watcher(watching);
  watcher.start();
  const auto recording_since = std::chrono::steady_clock::now();
  ASSERT_TRUE(eventually(
      [&] {
        const LinkHealth h = watcher.health();
        return receivedOn(h, core::log::kForwardImageTopic) >= 40 &&
               receivedOn(h, core::log::kDownwardImageTopic) >= 40 && receivedOn(h, core::log::kHeadingTopic) >= 30 &&
               receivedOn(h, kTelemetryTopic) >= 15 &&
               std::chrono::steady_clock::now() - recording_since >= 3s;
      },
      60s))
      << vehicle->err();
  recorder.signal(SIGINT);
  const auto code = recorder.wait(20s);
  ASSERT_TRUE(code);
  ASSERT_EQ(*code, 0) << recorder.err();
  const auto summary = nlohmann::json::parse(recorder.out());
  EXPECT_EQ(summary["stopped_by"], "SIGINT");
  EXPECT_EQ(summary["queue_overflows"], 0);
  const core::log::McapReader reader = core::log::McapReader::open(log.string());
  EXPECT_TRUE(reader.hasSummary());
  EXPECT_TRUE(reader.problems().empty());
  std::map<std::string, std::uint64_t> counts;
  const core::log::McapReadReport report = reader.readMessages({}, [&](const core::log::McapMessageView& m) {
    ++counts[m.channel->topic];
    return true;
  });
  EXPECT_TRUE(report.problems.empty());
  EXPECT_EQ(report.messages, reader.statistics().message_count);
  EXPECT_GT(counts[core::log::kForwardImageTopic], 30u);
  EXPECT_GT(counts[core::log::kDownwardImageTopic], 30u);
  EXPECT_GT(counts[core::log::kHeadingTopic], 20u);
  EXPECT_GT(counts[kTelemetryTopic], 10u);
  EXPECT_GT(counts[core::log::kLinkStatisticsTopic], 0u);
  EXPECT_EQ(counts[core::log::kHeadingTopic], summary["topics"][core::log::kHeadingTopic].get<std::uint64_t>());
}


TEST(LinkProcesses, PacedSetPointsAreAcknowledgedCountedAndRefusedWithoutTheRole) {
  const fs::path dir = dirFor("paced");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  VehicleLink link(stationAt(port, "paced"));
  link.start();
  ASSERT_TRUE(eventually([&] { return link.health().connected; }, 20s)) << vehicle->err();
  // Without the role: refused, counted, the reason kept and handed out. A set-point is never
  // sent late: one sent while the request channel still connects is dropped (requests_unsent),
  // so this sends as a pilot does, a few times a second, until the vehicle's refusal is back.
  ASSERT_TRUE(eventually(
      [&] {
        if (link.health().set_points_refused > 0) return true;
        link.sendPilotSetPoint({0.3, 0.0, 0.0});
        return eventually([&] { return link.health().set_points_refused > 0; }, 250ms);
      },
      10s));
  // Every one that went out is answered, a refusal still on its way too.
  ASSERT_TRUE(eventually(
      [&] {
        const LinkHealth now = link.health();
        return now.set_points_refused == now.set_points_sent;
      },
      5s));
  LinkHealth h = link.health();
  const std::uint64_t refused_sent = h.set_points_sent;
  const std::uint64_t refused = h.set_points_refused;
  EXPECT_GE(refused, 1u);
  EXPECT_EQ(h.set_points_accepted, 0u);
  EXPECT_FALSE(h.last_set_point_accepted);
  EXPECT_NE(h.last_set_point_refusal.find("does not hold the pilot role"), std::string::npos)
      << h.last_set_point_refusal;
  EXPECT_GE(h.last_set_point_ack_age_s, 0.0);
  bool refusal_handed_out = false;
  ASSERT_TRUE(eventually(
      [&] {
        while (auto a = link.popAck()) refusal_handed_out |= a->kind == "pilot" && !a->accepted;
        return refusal_handed_out;
      },
      5s));
  const std::optional<Ack> take = ackOf(link, link.takePilotRole());
  ASSERT_TRUE(take && take->accepted);
  // Paced by the caller: each set-point sent once, acknowledged as accepted.
  std::uint64_t sent = 0;
  ASSERT_TRUE(eventually(
      [&] {
        link.sendPilotSetPoint({0.3, -0.2, 0.1});
        ++sent;
        std::this_thread::sleep_for(40ms);
        const auto t = link.telemetry();
        return t && t->control() == "pilot" && t->surge() == 0.3 && t->sway() == -0.2 && t->yaw_rate() == 0.1;
      },
      10s));
  ASSERT_TRUE(eventually([&] { return link.health().set_points_accepted == sent; }, 5s));
  h = link.health();
  EXPECT_EQ(h.set_points_sent, sent + refused_sent);  // and the refused ones
  EXPECT_EQ(h.set_points_accepted, sent);
  EXPECT_EQ(h.set_points_refused, refused);
  EXPECT_TRUE(h.last_set_point_accepted);
  EXPECT_GT(h.last_set_point_round_trip_ms, 0.0);
  EXPECT_LT(h.last_set_point_ack_age_s, 5.0);
  // The caller stops sending: the vehicle's failsafe stops it.
  ASSERT_TRUE(eventually(
      [&] {
        const auto t = link.telemetry();
        return t && t->control() == "failsafe" && t->surge() == 0.0;
      },
      10s));
}

TEST(LinkProcesses, TheStationRecorderStoresTheLinkAndItsBookmarks) {
  const fs::path dir = dirFor("station_recorder");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  LinkRecorder recorder;
  VehicleLinkOptions options = stationAt(port, "recording-station");
  options.decode_frames = false;
  options.deliver_events = false;
  VehicleLink link(options);
  link.setRawTap([&](const WireMessage& m, std::int64_t arrival_ns) { recorder.tap(m, arrival_ns); });
  link.start();
  ASSERT_TRUE(eventually([&] { return link.description() && link.calibration(true) && link.calibration(false); }, 20s))
      << vehicle->err();
  EXPECT_FALSE(recorder.bookmark(core::Stamp::fromSeconds(1.0), "early", ""));  // nothing recorded yet
  core::ParameterRegistry parameters;
  core::defineCoreParameters(parameters);
  parameters.setFromText("laser.threshold", "41");  // before the recording: in its metadata
  EXPECT_FALSE(recorder.linkStatistics(tankside::LinkStatistics()));  // nothing recorded yet
  const fs::path path = dir / "station.mcap";
  recorder.start(path.string(), link, {}, &parameters);
  EXPECT_TRUE(recorder.recording());
  EXPECT_THROW(recorder.start((dir / "second.mcap").string(), link), std::runtime_error);
  const LinkHealth health_at_start = link.health();
  // A second of the link at least, and the 31 messages the statistics below must count.
  const auto one_second_from = std::chrono::steady_clock::now();
  auto messages = [](const LinkHealth& h) {
    std::uint64_t n = 0;
    for (const StreamStats& s : h.streams) n += s.received;
    return n;
  };
  ASSERT_TRUE(eventually(
      [&] {
        return messages(link.health()) > messages(health_at_start) + 30 &&
               std::chrono::steady_clock::now() - one_second_from >= 1s;
      },
      60s))
      << vehicle->err();
  const core::Stamp marked = core::Stamp::fromNanoseconds(VehicleLink::nowNs());
  EXPECT_TRUE(recorder.bookmark(marked, "bookmark 1", "the corner"));
  parameters.setFromText("laser.threshold", "37");
  parameters.setFromText("slam.filter", "fastslam");
  EXPECT_TRUE(recorder.linkStatistics(linkStatisticsBetween(health_at_start, link.health(), 1.0, VehicleLink::nowNs())));
  // Recorded until the link has brought 60 frames of each camera and 40 headings since the
  // start (and for 2.5 s at least): counts, so a slow vehicle makes the recording longer.
  const auto recording_since = std::chrono::steady_clock::now();
  ASSERT_TRUE(eventually(
      [&] {
        const LinkHealth h = link.health();
        for (const auto& [topic, wanted] : {std::pair<std::string, std::uint64_t>{core::log::kForwardImageTopic, 60},
                                            {core::log::kDownwardImageTopic, 60},
                                            {core::log::kHeadingTopic, 40}}) {
          if (receivedOn(h, topic) < receivedOn(health_at_start, topic) + wanted) return false;
        }
        return std::chrono::steady_clock::now() - recording_since >= 1500ms;
      },
      60s))
      << vehicle->err();
  const RecordingStatus during = recorder.status();
  EXPECT_TRUE(during.recording);
  EXPECT_GT(during.bytes, 0u);
  EXPECT_GT(during.free_bytes, 0u);
  EXPECT_GE(during.duration_s, 2.4);
  const RecordingStatus done = recorder.stop();
  EXPECT_FALSE(done.recording);
  EXPECT_EQ(done.queue_overflows, 0u);
  EXPECT_EQ(done.refused, 0u);
  EXPECT_EQ(done.bookmarks, 1u);
  EXPECT_EQ(done.parameter_changes, 2u);
  EXPECT_EQ(done.link_statistics, 1u);
  ASSERT_EQ(done.files.size(), 1u);
  parameters.setFromText("laser.threshold", "30");  // after the recording: nowhere
  EXPECT_EQ(done.bytes, fs::file_size(path));
  EXPECT_FALSE(recorder.bookmark(marked, "late", ""));

  const core::log::McapReader reader = core::log::McapReader::open(path.string());
  EXPECT_TRUE(reader.hasSummary());
  EXPECT_TRUE(reader.problems().empty());
  std::map<std::string, std::uint64_t> counts;
  std::vector<tankside::Bookmark> bookmarks;
  std::uint64_t bookmark_log_ns = 0;
  std::vector<tankside::ParameterChange> changes;
  std::vector<tankside::LinkStatistics> statistics;
  reader.readMessages({}, [&](const core::log::McapMessageView& m) {
    ++counts[m.channel->topic];
    if (m.channel->topic == core::log::kParameterChangeTopic) {
      changes.emplace_back();
      EXPECT_TRUE(changes.back().ParseFromArray(m.data, static_cast<int>(m.size)));
    }
    if (m.channel->topic == core::log::kLinkStatisticsTopic) {
      statistics.emplace_back();
      EXPECT_TRUE(statistics.back().ParseFromArray(m.data, static_cast<int>(m.size)));
    }
    if (m.channel->topic == core::log::kBookmarkTopic) {
      tankside::Bookmark b;
      EXPECT_TRUE(b.ParseFromArray(m.data, static_cast<int>(m.size)));
      bookmarks.push_back(b);
      bookmark_log_ns = m.header.log_time_ns;
    }
    return true;
  });
  // Everything the link brought while recording (60 frames of each camera, 40 headings at
  // least); no heartbeat (link-only) on the log.
  EXPECT_GE(counts[core::log::kForwardImageTopic], 60u);
  EXPECT_GE(counts[core::log::kDownwardImageTopic], 60u);
  EXPECT_GE(counts[core::log::kHeadingTopic], 40u);
  EXPECT_EQ(counts[kHeartbeatTopic], 0u);
  ASSERT_EQ(bookmarks.size(), 1u);
  EXPECT_EQ(bookmarks[0].label(), "bookmark 1");
  EXPECT_EQ(bookmarks[0].note(), "the corner");
  EXPECT_EQ(bookmark_log_ns, static_cast<std::uint64_t>(marked.nanoseconds()));
  // Every edit made while recording, in order, and the set in force at the start.
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].name(), "laser.threshold");
  EXPECT_EQ(changes[0].value(), "37.0");
  EXPECT_EQ(changes[1].name(), "slam.filter");
  EXPECT_EQ(changes[1].value(), "fastslam");
  EXPECT_EQ(changes[0].source(), "station");
  EXPECT_GE(changes[0].timestamp().seconds(), marked.nanoseconds() / 1000000000);
  std::string threshold_at_start;
  for (const core::log::McapMetadata& m : reader.readMetadata()) {
    if (m.name == "tankside.parameters" && m.metadata.contains("laser.threshold")) {
      threshold_at_start = m.metadata.at("laser.threshold");
    }
  }
  EXPECT_EQ(threshold_at_start, "41.0");
  ASSERT_EQ(statistics.size(), 1u);
  EXPECT_GT(statistics[0].messages_received(), 30u);  // a second of both cameras and the compass
  EXPECT_DOUBLE_EQ(statistics[0].interval_s(), 1.0);
}

}  // namespace
}  // namespace tankside::net
