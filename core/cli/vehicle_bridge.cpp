#include "vehicle_bridge.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <ostream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "link_arguments.h"
#include "number_arguments.h"
#include "parameter_arguments.h"
#include "sim_metadata.h"
#include "stop_signal.h"
#include "tankside/core/camera/camera_calibration_file.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/net/line_reader.h"
#include "tankside/net/link_parameters.h"
#include "tankside/net/link_protocol.h"
#include "tankside/net/nmea_heading.h"
#include "tankside/net/vehicle_server.h"

namespace tankside::cli {

namespace {

using Clock = std::chrono::steady_clock;

// Counters and sensor states shared by the sensor threads and the telemetry.
class BridgeState {
 public:
  void count(const std::string& name, std::uint64_t n = 1) {
    std::lock_guard lock(mutex_);
    counters_[name] += n;
  }
  void setSensor(const std::string& sensor, const std::string& state) {
    std::lock_guard lock(mutex_);
    sensors_[sensor] = state;
  }
  void fill(link::Telemetry& t) const {
    std::lock_guard lock(mutex_);
    for (const auto& [k, v] : counters_) (*t.mutable_counters())[k] = v;
    for (const auto& [k, v] : sensors_) (*t.mutable_sensors())[k] = v;
  }
  nlohmann::json json() const {
    std::lock_guard lock(mutex_);
    return {{"counters", counters_}, {"sensors", sensors_}};
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::uint64_t> counters_;
  std::map<std::string, std::string> sensors_;
};

bool allDigits(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

// One camera: a V4L2 device (number or /dev/video*) read at its own pace, or a video file
// played at its frame rate and looped. A device that fails is reopened every second.
void runCamera(const std::string& source, bool forward, net::VehicleServer& server,
               const core::log::ImageEncoding& encoding, BridgeState& state, std::atomic<bool>& stop,
               std::atomic<double>& exposure_request) {
  const std::string name = forward ? "forward_camera" : "down_camera";
  const bool device = allDigits(source) || source.rfind("/dev/", 0) == 0;
  std::uint64_t sequence = 0;
  while (!stop) {
    cv::VideoCapture capture;
    // A device index is a short run of digits (a longer one would not fit an int).
    const bool index = allDigits(source) && source.size() <= 4;
    const bool opened = index ? capture.open(std::stoi(source), cv::CAP_V4L2)
                                          : capture.open(source, device ? cv::CAP_V4L2 : cv::CAP_ANY);
    if (!opened || !capture.isOpened()) {
      state.setSensor(name, source + ": cannot open");
      state.count(name + "_open_failures");
      for (int i = 0; i < 10 && !stop; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    state.setSensor(name, "ok");
    double fps = capture.get(cv::CAP_PROP_FPS);
    if (!(fps > 0.0 && fps < 1000.0)) fps = 30.0;
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
    auto next = Clock::now();
    cv::Mat image;
    while (!stop) {
      const double exposure = exposure_request.exchange(std::nan(""));
      if (!std::isnan(exposure)) capture.set(cv::CAP_PROP_EXPOSURE, exposure);
      if (!capture.read(image) || image.empty()) {
        if (!device) {
          capture.set(cv::CAP_PROP_POS_FRAMES, 0);  // a file: loop
          if (capture.read(image) && !image.empty()) {
            state.count(name + "_loops");
          } else {
            state.setSensor(name, source + ": no frame after rewinding");
            break;
          }
        } else {
          state.setSensor(name, source + ": device stopped delivering frames");
          state.count(name + "_lost");
          break;
        }
      }
      core::EventHeader header;
      header.capture = core::Stamp::fromNanoseconds(net::VehicleServer::nowNs());
      header.sequence = sequence++;
      try {
        if (forward) {
          server.publishEvent(core::ForwardFrame{header, image}, encoding);
        } else {
          server.publishEvent(core::DownwardFrame{header, image}, encoding);
        }
        state.count(name + "_frames");
      } catch (const std::exception& e) {
        state.setSensor(name, std::string("frame not published: ") + e.what());
      }
      if (!device) {
        next += period;
        std::this_thread::sleep_until(next);
      }
    }
  }
}

// The compass: NMEA heading sentences, from a serial port at `baud` or from a file at
// `file_rate_hz` lines per second. A device that disappears is reopened every second.
void runCompass(const std::string& path, int baud, double file_rate_hz, net::VehicleServer& server,
                BridgeState& state, std::atomic<bool>& stop) {
  std::uint64_t sequence = 0;
  while (!stop) {
    std::unique_ptr<net::LineReader> reader;
    try {
      reader = std::make_unique<net::LineReader>(path, baud);
    } catch (const std::exception& e) {
      state.setSensor("compass", e.what());
      state.count("compass_open_failures");
      for (int i = 0; i < 10 && !stop; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    state.setSensor("compass", "ok");
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / file_rate_hz));
    auto next = Clock::now();
    while (!stop && !reader->ended()) {
      const auto line = reader->readLine(std::chrono::milliseconds(100));
      if (!line) continue;
      const std::int64_t arrival = net::VehicleServer::nowNs();
      if (line->truncated) {
        state.count("nmea_garbage");
        core::processLogger().logEvery("bridge.nmea", std::chrono::seconds(1), core::LogLevel::kWarning, "compass",
                                       path + ": a line longer than NMEA allows, dropped");
        continue;
      }
      const net::NmeaParse parse = net::parseNmeaHeading(line->text);
      switch (parse.kind) {
        case net::NmeaParse::Kind::kHeading: {
          core::HeadingMeasurement heading;
          heading.header.capture = core::Stamp::fromNanoseconds(arrival);
          heading.header.sequence = sequence++;
          heading.heading_rad = parse.heading->heading_rad;
          server.publishEvent(heading);
          state.count("nmea_headings");
          break;
        }
        case net::NmeaParse::Kind::kOther:
          state.count("nmea_other");
          break;
        case net::NmeaParse::Kind::kBadChecksum:
          state.count("nmea_bad_checksum");
          core::processLogger().logEvery("bridge.nmea", std::chrono::seconds(1), core::LogLevel::kWarning, "compass",
                                         path + ": " + parse.why);
          break;
        case net::NmeaParse::Kind::kGarbage:
          state.count("nmea_garbage");
          core::processLogger().logEvery("bridge.nmea", std::chrono::seconds(1), core::LogLevel::kWarning, "compass",
                                         path + ": not a heading sentence: " + parse.why);
          break;
      }
      if (reader->isRegularFile()) {
        next += period;
        std::this_thread::sleep_until(next);
      }
    }
    if (reader->ended()) {
      state.setSensor("compass", path + ": " + reader->endReason());
      state.count("compass_lost");
      core::processLogger().warning("compass", path + ": " + reader->endReason());
      if (reader->isRegularFile()) {
        // A file has been read whole: nothing comes back.
        while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        return;
      }
      for (int i = 0; i < 10 && !stop; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
}

foxglove::CameraCalibration calibrationFile(const std::string& path, const char* frame) {
  const core::CameraModel camera = core::readCameraCalibration(path);
  const auto& k = camera.intrinsics();
  const auto& d = camera.distortion();
  return calibration(frame, k.width_px, k.height_px, k.fx_px, k.fy_px, k.cx_px, k.cy_px,
                     {d.k1, d.k2, d.p1, d.p2, d.k3});
}

}  // namespace

int runHardwareVehicle(const CommandLine& command_line, std::ostream& out, std::ostream& err) {
  const auto forward = command_line.value("--forward-camera");
  const auto down = command_line.value("--down-camera");
  const auto compass = command_line.value("--compass");
  if (!forward || !down || !compass) {
    throw UsageError("vehicle: the bridge needs --forward-camera, --down-camera and --compass");
  }
  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  net::defineLinkParameters(registry);
  applyParameterArguments(command_line, registry);
  const net::LinkParameters link_parameters = net::linkParametersFrom(registry);
  const int baud = static_cast<int>(wholeNumberOption(command_line, "vehicle", "--baud", 4800, 1, 4000000));
  const double file_rate_hz = realOption(command_line, "vehicle", "--compass-rate-hz", 10.0, 0.0, 1000.0, true);
  const double exit_after_s = realOption(command_line, "vehicle", "--exit-after", 0.0, 0.0, 1e9, true);

  std::vector<std::pair<std::string, std::string>> calibrations;
  if (const auto f = command_line.value("--calib-forward")) {
    calibrations.emplace_back(core::log::kForwardCalibrationTopic,
                              calibrationFile(*f, core::log::kForwardCameraFrame).SerializeAsString());
  }
  if (const auto f = command_line.value("--calib-down")) {
    calibrations.emplace_back(core::log::kDownwardCalibrationTopic,
                              calibrationFile(*f, core::log::kDownwardCameraFrame).SerializeAsString());
  }

  net::VehicleServerOptions server_options = vehicleServerOptionsFrom(command_line);
  server_options.command_timeout_s = link_parameters.command_timeout_s;
  StopSignalGuard stop_guard;
  LogToStream log_to_err(err);
  net::VehicleServer server(server_options);
  err << "tankside-cli vehicle: hardware bridge on " << server_options.bind.toZmqAddress()
      << (server_options.curve ? ", CURVE" : "") << "\n";
  link::VehicleDescription description;
  description.set_kind("hardware");
  (*description.mutable_properties())["forward_camera"] = *forward;
  (*description.mutable_properties())["down_camera"] = *down;
  (*description.mutable_properties())["compass"] = *compass;
  server.setDescription(description, calibrations);

  BridgeState state;
  std::atomic<bool> stop{false};
  std::atomic<double> forward_exposure{std::nan("")};
  std::atomic<double> down_exposure{std::nan("")};
  server.setSettingHandler([&](const std::string& name, const std::string& value) -> std::string {
    if (name == "forward_camera.exposure" || name == "down_camera.exposure") {
      double v = 0.0;
      std::size_t used = 0;
      try {
        v = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != value.size() || !std::isfinite(v)) return name + ": '" + value + "' is not a number";
      (name == "forward_camera.exposure" ? forward_exposure : down_exposure) = v;
      return "";
    }
    return "this bridge has no setting '" + name + "' (it has forward_camera.exposure, down_camera.exposure)";
  });

  core::log::ImageEncoding encoding;
  encoding.jpeg_quality = link_parameters.jpeg_quality;
  std::thread forward_thread(
      [&] { runCamera(*forward, true, server, encoding, state, stop, forward_exposure); });
  std::thread down_thread([&] { runCamera(*down, false, server, encoding, state, stop, down_exposure); });
  std::thread compass_thread([&] { runCompass(*compass, baud, file_rate_hz, server, state, stop); });

  const auto started = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };
  net::ControlMode last_mode = net::ControlMode::kAutonomous;
  auto next_telemetry = Clock::now();
  while (!StopSignalGuard::stopRequested() && !(exit_after_s > 0.0 && elapsed() >= exit_after_s)) {
    const net::ControlOutput control = server.control();
    if (Clock::now() >= next_telemetry || control.mode != last_mode) {
      link::Telemetry t;
      const std::int64_t now = net::VehicleServer::nowNs();
      t.set_timestamp_ns(now);
      // The bridge drives no thrusters; the thrust it would command is reported all the same.
      t.set_control(control.mode == net::ControlMode::kAutonomous ? "idle" : net::controlModeName(control.mode));
      t.set_pilot_station(control.holder);
      t.set_surge(control.thrust.surge);
      t.set_sway(control.thrust.sway);
      t.set_yaw_rate(control.thrust.yaw_rate);
      t.set_command_age_s(control.command_age_s);
      state.fill(t);
      for (const auto& [name, count] : server.counters()) (*t.mutable_counters())[name] = count;
      server.publish(net::kTelemetryTopic, t, now);
      next_telemetry = Clock::now() + std::chrono::milliseconds(50);
      last_mode = control.mode;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  stop = true;
  forward_thread.join();
  down_thread.join();
  compass_thread.join();
  nlohmann::json result = state.json();
  result["elapsed_s"] = elapsed();
  result["link"] = server.counters();
  out << result.dump() << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
