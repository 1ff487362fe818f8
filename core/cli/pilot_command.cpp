#include <chrono>
#include <cmath>
#include <ostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "link_arguments.h"
#include "number_arguments.h"
#include "stop_signal.h"
#include "subcommands.h"
#include "tankside/net/vehicle_link.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli pilot --connect ENDPOINT [--surge S] [--sway S] [--yaw-rate S]\n"
    "                          [--duration S] [--hand-over-to STATION] [--keep]\n"
    "                          [--name STATION] [--curve-secret STATION_secret --vehicle-key VEHICLE]\n\n"
    "Pilots a vehicle headless: takes the pilot role (refused, with the vehicle's reason, when\n"
    "another station holds it), holds the set-point (each axis in [-1, 1], default 0) for\n"
    "--duration S (default 5; until SIGINT/SIGTERM), sent at 20 Hz, then releases the role\n"
    "(the vehicle resumes its own control), hands it over to --hand-over-to, or with --keep\n"
    "leaves it held, so the vehicle's failsafe stops it.\n\n"
    "Prints one JSON object: {\"station\",\"took_role\",\"reason\",\"set_points_sent\",\n"
    "\"refused\",\"released\",\"telemetry\":{\"control\",\"surge\",...},\"clock_offset_ms\",\n"
    "\"clock_uncertainty_ms\"}. Exit 1 when the role was refused or the vehicle never answered.\n";

double axis(const CommandLine& c, const char* name) {
  return realOption(c, "pilot", name, 0.0, -1.0, 1.0);
}

std::optional<net::Ack> waitAck(net::VehicleLink& link, std::uint64_t id, double timeout_s,
                                std::vector<net::Ack>* others) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(timeout_s * 1e3));
  while (std::chrono::steady_clock::now() < until && !StopSignalGuard::stopRequested()) {
    while (auto ack = link.popAck()) {
      if (ack->request_id == id) return ack;
      if (others != nullptr) others->push_back(*ack);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::nullopt;
}

}  // namespace

int runPilotCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = stationLinkOptions();
  for (const char* name : {"--surge", "--sway", "--yaw-rate", "--duration", "--hand-over-to", "--wait"}) {
    options.push_back({name, true, false});
  }
  options.push_back({"--keep", false, false});
  CommandLine command_line("pilot", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(0, 0, "no positional arguments");
  const net::SetPoint set_point{axis(command_line, "--surge"), axis(command_line, "--sway"),
                                axis(command_line, "--yaw-rate")};
  const double duration_s = realOption(command_line, "pilot", "--duration", 5.0, 0.0, 1e6, true);
  const double wait_s = realOption(command_line, "pilot", "--wait", 10.0, 0.0, 1e6, true);
  net::VehicleLinkOptions link_options = vehicleLinkOptionsFrom(command_line, "pilot");
  link_options.decode_frames = false;
  link_options.deliver_events = false;
  StopSignalGuard stop_guard;
  LogToStream log_to_err(err);
  net::VehicleLink link(link_options);
  link.start();

  using Clock = std::chrono::steady_clock;
  const auto wait_until = Clock::now() + std::chrono::milliseconds(static_cast<int>(wait_s * 1e3));
  while (!link.health().connected && Clock::now() < wait_until && !StopSignalGuard::stopRequested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  nlohmann::json result;
  result["station"] = link.stationName();
  if (!link.health().connected) {
    const net::LinkHealth h = link.health();
    err << "tankside-cli pilot: " << h.endpoint << ": no vehicle answered within " << wait_s << " s"
        << (link_options.curve ? " (with CURVE a wrong --vehicle-key, or a station key the vehicle does not allow, "
                                 "looks the same)"
                               : "")
        << (h.last_problem.empty() ? "" : " (" + h.last_problem + ")") << "\n";
    return kExitBadInput;
  }
  const auto take = waitAck(link, link.takePilotRole(), 5.0, nullptr);
  if (!take || !take->accepted) {
    const std::string reason = take ? take->reason : "no answer to the pilot-role request";
    err << "tankside-cli pilot: " << reason << "\n";
    result["took_role"] = false;
    result["reason"] = reason;
    out << result.dump() << "\n";
    return kExitBadInput;
  }
  result["took_role"] = true;
  err << "tankside-cli pilot: " << link.stationName() << " holds the pilot role\n";
  std::vector<net::Ack> refused;
  const auto started = Clock::now();
  while (!StopSignalGuard::stopRequested() &&
         std::chrono::duration<double>(Clock::now() - started).count() < duration_s) {
    link.setPilotSetPoint(set_point);
    while (auto ack = link.popAck()) {
      if (!ack->accepted) refused.push_back(*ack);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  link.clearPilotSetPoint();
  if (const auto to = command_line.value("--hand-over-to")) {
    const auto ack = waitAck(link, link.handOverPilotRole(*to), 3.0, nullptr);
    result["handed_over"] = ack && ack->accepted;
    if (ack && !ack->accepted) result["hand_over_reason"] = ack->reason;
  } else if (!command_line.has("--keep")) {
    const auto ack = waitAck(link, link.releasePilotRole(), 3.0, nullptr);
    result["released"] = ack && ack->accepted;
  }
  const net::LinkHealth h = link.health();
  result["set_points_sent"] = h.set_points_sent;
  result["refused"] = refused.size();
  if (!refused.empty()) result["refused_reason"] = refused.back().reason;
  if (const auto t = link.telemetry()) {
    result["telemetry"] = {{"control", t->control()}, {"surge", t->surge()}, {"sway", t->sway()},
                           {"yaw_rate", t->yaw_rate()}, {"pilot_station", t->pilot_station()}};
  }
  if (h.clock) {
    result["clock_offset_ms"] = static_cast<double>(h.clock->offset_ns) * 1e-6;
    result["clock_uncertainty_ms"] = static_cast<double>(h.clock->uncertainty_ns) * 1e-6;
  }
  out << result.dump() << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
