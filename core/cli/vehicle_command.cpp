#include <chrono>
#include <mutex>
#include <cmath>
#include <ostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "link_arguments.h"
#include "number_arguments.h"
#include "parameter_arguments.h"
#include "sim_metadata.h"
#include "stop_signal.h"
#include "subcommands.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/logging/logger.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/camera_controls.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/sim/simulated_trial.h"
#include "tankside/net/link_parameters.h"
#include "tankside/net/link_protocol.h"
#include "tankside/net/vehicle_server.h"
#include "vehicle_bridge.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli vehicle --sim [--scenario NAME|FILE.yaml] [--seed N] [--duration S]\n"
    "                            [--bind ENDPOINT] [--name NAME] [--exit-after S]\n"
    "                            [--curve-secret VEHICLE_secret --allow STATIONS]\n"
    "                            [--params P.yaml]... [--set key=value]...\n"
    "       tankside-cli vehicle --forward-camera DEV_OR_FILE --down-camera DEV_OR_FILE\n"
    "                            --compass SERIAL_OR_FILE [--baud N] [--compass-rate-hz R]\n"
    "                            [--calib-forward F.yaml] [--calib-down F.yaml] [--bind ...]\n\n"
    "The vehicle's side of the link (net/PROTOCOL.md): publishes every sensor stream on\n"
    "ENDPOINT (default 127.0.0.1:5600, loopback only; requests on the next port), answers\n"
    "pilot set-points, settings and pilot-role requests, and sets zero thrust when piloted\n"
    "and no set-point came for link.command_timeout_s (default 0.5 s).\n\n"
    "--sim: the simulated vehicle in real time (scenario paper-room unless --scenario names\n"
    "another), driving the scenario's route unless a station pilots it; a trial that ends\n"
    "begins again with the next seed. Publishes both cameras, the compass, the ground truth,\n"
    "calibrations, its description and telemetry (the thrust it commands).\n"
    "--forward-camera/--down-camera/--compass: the bridge for real hardware: cameras through\n"
    "OpenCV (a V4L2 device such as /dev/video0 or its number, or a video file, played at its\n"
    "frame rate and looped), the compass as NMEA 0183 HDG/HDT/HDM sentences from a serial\n"
    "port (--baud, default 4800) or a file (--compass-rate-hz lines per second, default 10).\n\n"
    "--curve-secret/--allow: CURVE on every channel; only stations whose public certificate\n"
    "is in STATIONS (a certificate file or a directory of them) get in (tankside-cli keygen).\n"
    "--exit-after S stops after S seconds. SIGINT/SIGTERM stop cleanly. On exit prints one\n"
    "JSON object: {\"published\":{topic: count},\"laps\",\"elapsed_s\",\"counters\"}.\n";

std::int64_t nowNs() { return net::VehicleServer::nowNs(); }

link::VehicleDescription simDescription(const core::Scenario& scenario, const core::SimOptions& options) {
  link::VehicleDescription d;
  d.set_kind("simulation");
  (*d.mutable_properties())["scenario"] = scenario.name;
  (*d.mutable_properties())["seed"] = std::to_string(options.seed);
  (*d.mutable_properties())["laser_baseline_m"] = std::to_string(options.forward.laser.baseline_m);
  (*d.mutable_properties())["downward_metres_per_pixel"] = std::to_string(options.downward.metresPerPixel());
  d.mutable_start()->set_x_m(scenario.start.x());
  d.mutable_start()->set_y_m(scenario.start.y());
  d.mutable_start()->set_theta_rad(scenario.start.theta());
  auto add = [&](const core::Polygon2& polygon) {
    link::Polygon* p = d.add_outline();
    for (const Eigen::Vector2d& v : polygon) {
      auto* pose = p->add_vertices();
      pose->set_x_m(v.x());
      pose->set_y_m(v.y());
    }
  };
  add(scenario.walls_m);
  for (const auto& pillar : scenario.pillars_m) add(pillar);
  return d;
}

int runSimVehicle(const CommandLine& command_line, std::ostream& out, std::ostream& err) {
  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  net::defineLinkParameters(registry);
  applyParameterArguments(command_line, registry);
  if (const auto seed = command_line.value("--seed")) registry.setFromText("sim.seed", *seed);
  if (const auto duration = command_line.value("--duration")) registry.setFromText("sim.duration_s", *duration);
  core::SimOptions sim_options = core::simOptionsFrom(registry);
  const net::LinkParameters link_parameters = net::linkParametersFrom(registry);
  const core::Scenario scenario = core::loadScenarioFile(
      core::resolveScenario(command_line.value("--scenario").value_or("paper-room"), core::bundledScenarioDirectories()));
  const double exit_after_s = realOption(command_line, "vehicle", "--exit-after", 0.0, 0.0, 1e9, true);

  net::VehicleServerOptions server_options = vehicleServerOptionsFrom(command_line);
  if (server_options.vehicle_name == "vehicle") server_options.vehicle_name = "simulated " + scenario.name;
  server_options.command_timeout_s = link_parameters.command_timeout_s;
  StopSignalGuard stop_guard;
  LogToStream log_to_err(err);
  net::VehicleServer server(server_options);
  err << "tankside-cli vehicle: simulated '" << scenario.name << "' on " << server_options.bind.toZmqAddress()
      << " (requests on port " << server_options.bind.port + net::kRequestPortOffset << ")"
      << (server_options.curve ? ", CURVE" : "") << "\n";

  const core::log::MissionMetadata metadata = missionMetadata(scenario, sim_options, registry);
  std::vector<std::pair<std::string, std::string>> calibrations;
  for (const auto& c : metadata.calibrations) {
    calibrations.emplace_back(c.frame_id() == core::log::kForwardCameraFrame ? core::log::kForwardCalibrationTopic
                                                                             : core::log::kDownwardCalibrationTopic,
                              c.SerializeAsString());
  }
  server.setDescription(simDescription(scenario, sim_options), calibrations);
  // A setting arrives on the server's request thread and is taken up by the loop below
  // before it renders anything more: every frame captured after the reply's applied time
  // shows it (the simulator never renders ahead of real time).
  std::mutex controls_mutex;
  core::CameraControls requested_controls;  // guarded by controls_mutex
  server.setSettingHandler([&](const std::string& name, const std::string& value) -> std::string {
    std::lock_guard lock(controls_mutex);
    const std::string why = core::applyVehicleSetting(requested_controls, name, value);
    if (why.empty()) {
      core::processLogger().info("vehicle", "setting " + name + " = " + value);
    } else {
      core::processLogger().warning("vehicle", "setting refused: " + why);
    }
    return why.empty() ? why : "the simulated vehicle refuses it: " + why;
  });

  core::log::ImageEncoding encoding;
  encoding.jpeg_quality = link_parameters.jpeg_quality;
  std::map<std::string, std::uint64_t> published;
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  int lap = 0;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };
  auto finished = [&] { return StopSignalGuard::stopRequested() || (exit_after_s > 0.0 && elapsed() >= exit_after_s); };

  while (!finished()) {
    core::SimulatedTrial trial(scenario, sim_options);
    const std::int64_t epoch_ns = nowNs();
    const auto lap_start = Clock::now();
    std::int64_t next_telemetry_ns = 0;
    net::ControlMode last_mode = net::ControlMode::kAutonomous;
    bool first = true;
    while (!finished() && !trial.finished()) {
      const net::ControlOutput control = server.control();
      if (control.mode == net::ControlMode::kAutonomous) {
        trial.followRoute();
      } else {
        core::PilotCommand command;
        command.surge = control.thrust.surge;
        command.sway = control.thrust.sway;
        command.yaw_rate = control.thrust.yaw_rate;
        trial.setPilotCommand(command);
      }
      const double lap_s = std::chrono::duration<double>(Clock::now() - lap_start).count();
      const core::Stamp target = core::Stamp::fromSeconds(std::min(lap_s, trial.end().seconds()));
      {
        // Read after the target: a setting applied before the target's time is in force
        // for every frame up to it.
        std::lock_guard lock(controls_mutex);
        if (!(requested_controls == trial.cameraControls())) trial.setCameraControls(requested_controls);
      }
      for (core::TrialEvent& e : trial.runUntil(target)) {
        core::EventHeader& header = core::headerOf(e.event);
        header.capture = core::Stamp::fromNanoseconds(epoch_ns + header.capture.nanoseconds());
        try {
          server.publishEvent(e.event, encoding);
          ++published[core::eventKindName(e.event)];
        } catch (const std::exception& ex) {
          err << "tankside-cli vehicle: " << core::eventKindName(e.event) << " not published: " << ex.what() << "\n";
        }
      }
      const std::int64_t now = nowNs();
      // A simulator slower than real time stamps its events late: say so, never hide it.
      const double lag_s = std::chrono::duration<double>(Clock::now() - lap_start).count() - trial.now().seconds();
      if (lag_s > 0.25 && !trial.finished()) {
        core::processLogger().logEvery("vehicle.lag", std::chrono::seconds(5), core::LogLevel::kWarning, "vehicle",
                                       "the simulator runs " + std::to_string(lag_s) + " s behind real time");
      }
      if (first || now >= next_telemetry_ns || control.mode != last_mode) {
        link::Telemetry t;
        t.set_timestamp_ns(now);
        t.set_control(control.mode == net::ControlMode::kAutonomous ? "route" : net::controlModeName(control.mode));
        t.set_pilot_station(control.holder);
        const bool autonomous = control.mode == net::ControlMode::kAutonomous;
        t.set_surge(autonomous ? trial.thrust().surge : control.thrust.surge);
        t.set_sway(autonomous ? trial.thrust().sway : control.thrust.sway);
        t.set_yaw_rate(autonomous ? trial.thrust().yaw_rate : control.thrust.yaw_rate);
        t.set_command_age_s(control.command_age_s);
        t.set_lap(lap);
        (*t.mutable_counters())["sim_lag_ms"] = static_cast<std::uint64_t>(std::max(0.0, lag_s) * 1e3);
        for (const auto& [name, count] : server.counters()) (*t.mutable_counters())[name] = count;
        server.publish(net::kTelemetryTopic, t, now);
        ++published["telemetry"];
        next_telemetry_ns = now + static_cast<std::int64_t>(net::kTelemetryPeriodS * 1e9);
        last_mode = control.mode;
        first = false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
    ++sim_options.seed;
    ++lap;
  }

  nlohmann::json result;
  result["published"] = published;
  result["laps"] = lap;
  result["elapsed_s"] = elapsed();
  result["counters"] = server.counters();
  result["stopped_by_signal"] = StopSignalGuard::signalNumber();
  out << result.dump() << "\n";
  return kExitOk;
}

}  // namespace

int runVehicleCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = parameterOptions();
  for (OptionSpec& o : vehicleLinkOptions()) options.push_back(o);
  for (const char* name : {"--scenario", "--seed", "--duration", "--exit-after", "--forward-camera", "--down-camera",
                           "--compass", "--baud", "--compass-rate-hz", "--calib-forward", "--calib-down"}) {
    options.push_back({name, true, false});
  }
  options.push_back({"--sim", false, false});
  CommandLine command_line("vehicle", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(0, 0, "no positional arguments");
  const bool hardware = command_line.has("--forward-camera") || command_line.has("--down-camera") ||
                        command_line.has("--compass");
  if (command_line.has("--sim") == hardware) {
    throw UsageError("vehicle: either --sim or the hardware (--forward-camera, --down-camera, --compass)");
  }
  if (command_line.has("--sim")) return runSimVehicle(command_line, out, err);
  return runHardwareVehicle(command_line, out, err);
}

}  // namespace tankside::cli
