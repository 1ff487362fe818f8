#include <chrono>
#include <cmath>
#include <ostream>
#include <thread>

#include <google/protobuf/descriptor.h>
#include <nlohmann/json.hpp>

#include "command_line.h"
#include "link_arguments.h"
#include "number_arguments.h"
#include "stop_signal.h"
#include "subcommands.h"
#include "tankside/core/log/event_codec.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/net/link_protocol.h"
#include "tankside/net/link_statistics.h"
#include "tankside/net/vehicle_link.h"
#include "tankside/operator.pb.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli record --connect ENDPOINT --out MISSION.mcap [--duration S] [--wait S]\n"
    "                           [--name STATION] [--curve-secret STATION_secret --vehicle-key VEHICLE]\n\n"
    "Records a live vehicle link as a mission log, headless. Every message is stored as it\n"
    "arrived, byte for byte (the link's frames are the log's messages), on the log's topics,\n"
    "with the vehicle's telemetry and, once a second, the link's statistics\n"
    "(/station/link_statistics). The file starts once the vehicle has described itself\n"
    "(--wait S for it, default 10; a vehicle that never answers is an error naming the\n"
    "endpoint). SIGINT or SIGTERM (or --duration S) closes the file cleanly, summary and\n"
    "indexes written; after a SIGKILL, `tankside-cli recover` repairs it.\n\n"
    "Prints one JSON object: {\"files\",\"messages\",\"topics\":{topic: count},\"duration_s\",\n"
    "\"queue_overflows\",\"malformed\",\"gaps\",\"stopped_by\"}.\n";

struct Arrival {
  net::WireMessage message;
  std::int64_t arrival_ns = 0;
};

}  // namespace

int runRecordCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = stationLinkOptions();
  options.push_back({"--out", true, false});
  options.push_back({"--duration", true, false});
  options.push_back({"--wait", true, false});
  CommandLine command_line("record", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(0, 0, "no positional arguments");
  const auto path = command_line.value("--out");
  if (!path) throw UsageError("record: --out MISSION.mcap is required");
  const double duration_s = realOption(command_line, "record", "--duration", 0.0, 0.0, 1e9, true);
  const double wait_s = realOption(command_line, "record", "--wait", 10.0, 0.0, 1e6, true);
  net::VehicleLinkOptions link_options = vehicleLinkOptionsFrom(command_line, "record");
  link_options.deliver_events = false;
  link_options.decode_frames = false;
  if (link_options.station_name.empty()) link_options.station_name = "recorder-" + std::to_string(::getpid());

  StopSignalGuard stop_guard;
  LogToStream log_to_err(err);
  net::WakeSignal arrived;
  net::BoundedQueue<Arrival> queue(50000, &arrived);
  net::VehicleLink link(link_options);
  link.setRawTap([&](const net::WireMessage& m, std::int64_t arrival_ns) {
    if (m.topic == net::kHeartbeatTopic) return;
    queue.push(Arrival{m, arrival_ns});
  });
  link.start();

  using Clock = std::chrono::steady_clock;
  const auto wait_until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s));
  while (!StopSignalGuard::stopRequested() && Clock::now() < wait_until &&
         !(link.description() && link.health().connected)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!link.description()) {
    const net::LinkHealth h = link.health();
    err << "tankside-cli record: " << h.endpoint << ": no vehicle answered within " << wait_s << " s"
        << (link_options.curve ? " (with CURVE a wrong --vehicle-key, or a station key the vehicle does not allow, "
                                 "looks the same)"
                               : "")
        << (h.last_problem.empty() ? "" : " (" + h.last_problem + ")") << "\n";
    return kExitBadInput;
  }
  // The calibrations come with the description; give them a moment if they are behind it.
  for (int i = 0; i < 25 && !(link.calibration(true) && link.calibration(false)); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  core::log::MissionMetadata metadata;
  const link::VehicleDescription description = *link.description();
  metadata.vehicle["name"] = description.name();
  metadata.vehicle["kind"] = description.kind();
  metadata.vehicle["endpoint"] = link.health().endpoint;
  metadata.vehicle["command_timeout_s"] = std::to_string(description.command_timeout_s());
  for (const auto& [k, v] : description.properties()) metadata.vehicle[k] = v;
  for (const bool forward : {true, false}) {
    if (const auto c = link.calibration(forward)) metadata.calibrations.push_back(*c);
  }
  core::log::MissionRecorder recorder(*path, metadata);
  err << "tankside-cli record: recording '" << description.name() << "' at " << link.health().endpoint << " to "
      << *path << "\n";

  std::map<std::string, std::uint64_t> topics;
  std::uint64_t written = 0;
  std::uint64_t refused = 0;
  std::uint64_t statistics_sequence = 0;
  const auto started = Clock::now();
  auto next_statistics = started + std::chrono::seconds(1);
  net::LinkHealth previous = link.health();
  auto previous_at = started;
  auto finished = [&] {
    return StopSignalGuard::stopRequested() ||
           (duration_s > 0.0 && std::chrono::duration<double>(Clock::now() - started).count() >= duration_s);
  };
  while (true) {
    const bool last_round = finished() || recorder.stopped();
    const std::uint64_t seen = arrived.generation();
    int drained = 0;
    while (auto item = queue.pop()) {
      ++drained;
      const google::protobuf::Descriptor* descriptor =
          google::protobuf::DescriptorPool::generated_pool()->FindMessageTypeByName(item->message.schema);
      if (descriptor == nullptr) continue;  // the link checked it; cannot happen
      const core::log::RecordResult r = recorder.recordSerialized(
          item->message.topic, *descriptor, item->message.payload,
          core::Stamp::fromNanoseconds(item->message.capture_ns), core::Stamp::fromNanoseconds(item->arrival_ns),
          item->message.sequence);
      if (r.written) {
        ++written;
        ++topics[item->message.topic];
      } else {
        ++refused;
      }
    }
    const auto now = Clock::now();
    if (now >= next_statistics || last_round) {
      const net::LinkHealth h = link.health();
      const std::int64_t now_ns = net::VehicleLink::nowNs();
      const double interval = std::chrono::duration<double>(now - previous_at).count();
      const tankside::LinkStatistics s = net::linkStatisticsBetween(previous, h, interval, now_ns);
      const core::Stamp stamp = core::Stamp::fromNanoseconds(now_ns);
      if (recorder.recordMessage(core::log::kLinkStatisticsTopic, s, stamp, stamp, statistics_sequence++).written) {
        ++topics[core::log::kLinkStatisticsTopic];
        ++written;
      }
      previous = h;
      previous_at = now;
      next_statistics = now + std::chrono::seconds(1);
    }
    if (last_round) break;
    if (drained == 0) arrived.waitChanged(seen, std::chrono::milliseconds(100));
  }
  link.stop();
  // What arrived between the last round and the link's stop.
  while (auto item = queue.pop()) {
    const google::protobuf::Descriptor* descriptor =
        google::protobuf::DescriptorPool::generated_pool()->FindMessageTypeByName(item->message.schema);
    if (descriptor == nullptr) continue;
    if (recorder
            .recordSerialized(item->message.topic, *descriptor, item->message.payload,
                              core::Stamp::fromNanoseconds(item->message.capture_ns),
                              core::Stamp::fromNanoseconds(item->arrival_ns), item->message.sequence)
            .written) {
      ++written;
      ++topics[item->message.topic];
    }
  }
  const std::string stop_reason = recorder.stopReason();
  recorder.close();

  const net::LinkHealth h = link.health();
  std::uint64_t gaps = 0;
  for (const auto& st : h.streams) gaps += st.gaps;
  nlohmann::json result;
  result["files"] = recorder.files();
  result["messages"] = written;
  result["refused"] = refused;
  result["topics"] = topics;
  result["duration_s"] = std::chrono::duration<double>(Clock::now() - started).count();
  result["queue_overflows"] = queue.overflows();
  result["malformed"] = h.malformed;
  result["gaps"] = gaps;
  result["link_losses"] = h.link_losses;
  result["vehicle_restarts"] = h.vehicle_restarts;
  result["stopped_by"] = StopSignalGuard::signalNumber() == SIGINT    ? "SIGINT"
                         : StopSignalGuard::signalNumber() == SIGTERM ? "SIGTERM"
                         : !stop_reason.empty()                       ? stop_reason
                                                                      : "duration";
  out << result.dump() << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
