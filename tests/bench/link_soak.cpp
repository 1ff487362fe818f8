// The link's soak (issue 13): a simulated vehicle as a real process (tankside-cli vehicle
// --sim) and a station consuming it through VehicleLinkSource, for a given time, with an
// optional stall of the consumer. Exits 1 when a heading was lost (a sequence gap, seen by
// the consumer or by the link) or the event queue overflowed.
//
//   link_soak CLI [--seconds 600] [--stall-at S --stall-for 2] [--port 5680] [--light]
// The full soak: build/release/tests/bench/link_soak build/release/core/tankside-cli --seconds 600 --stall-at 30
// Prints one JSON object: headings (received, gaps), frames per camera (taken, dropped, rate),
// frame age at take (capture to consumer, clock offset removed: median, p99), after the
// stall the age of the first frame taken, the clock offset and its uncertainty.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "tankside/net/vehicle_link_source.h"

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace std::chrono_literals;
  using Clock = std::chrono::steady_clock;
  if (argc < 2) {
    std::cerr << "usage: link_soak CLI [--seconds S] [--stall-at S --stall-for S] [--port P] [--light]\n";
    return 2;
  }
  const std::string cli = argv[1];
  double seconds = 600.0, stall_at = -1.0, stall_for = 2.0;
  int port = 5680;
  std::vector<std::string> sim_settings;
  for (int i = 2; i < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--light") {
      // 320x240 cameras and a coarser floor, at the full rates: keeps real time when the
      // machine is shared.
      for (const char* setting : {"sim.floor.texel_m=0.004", "sim.forward.width_px=320", "sim.forward.height_px=240",
                                  "sim.forward.cx_px=160", "sim.forward.cy_px=120", "sim.forward.fx_px=281",
                                  "sim.forward.fy_px=280", "sim.downward.width_px=320",
                                  "sim.downward.height_px=240", "sim.downward.focal_px=200"}) {
        sim_settings.push_back("--set");
        sim_settings.push_back(setting);
      }
      --i;
      continue;
    }
    if (i + 1 >= argc) {
      std::cerr << "link_soak: " << key << " needs a value\n";
      return 2;
    }
    const double value = std::atof(argv[i + 1]);
    if (key == "--seconds") seconds = value;
    else if (key == "--stall-at") stall_at = value;
    else if (key == "--stall-for") stall_for = value;
    else if (key == "--port") port = static_cast<int>(value);
    else {
      std::cerr << "link_soak: unknown option " << key << "\n";
      return 2;
    }
  }
  const auto log_base = std::filesystem::temp_directory_path() / ("link_soak_" + std::to_string(::getpid()));
  std::vector<std::string> vehicle_args = {"vehicle", "--sim", "--bind", "127.0.0.1:" + std::to_string(port),
                                           "--exit-after", std::to_string(seconds + 60.0)};
  vehicle_args.insert(vehicle_args.end(), sim_settings.begin(), sim_settings.end());
  tankside::testing::ChildProcess vehicle(cli, vehicle_args, log_base);
  tankside::net::VehicleLinkOptions options;
  options.vehicle = {"127.0.0.1", static_cast<std::uint16_t>(port)};
  options.station_name = "soak";
  tankside::net::VehicleLinkSource source(options);
  // Connected, and the simulator producing (building the floor takes a while).
  if (!tankside::testing::eventually(
          [&] { return source.link().health().connected && source.link().peekEventCapture().has_value(); }, 60s)) {
    std::cerr << "link_soak: the vehicle never answered: " << vehicle.err() << "\n";
    return 1;
  }
  std::vector<double> ages_ms;
  std::uint64_t headings = 0, consumer_gaps = 0, forward = 0, downward = 0;
  std::optional<std::uint64_t> last_heading;
  double age_after_stall_ms = -1.0;
  bool stalled = false, after_stall = false;
  const auto start = Clock::now();
  while (Clock::now() - start < std::chrono::duration<double>(seconds)) {
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (stall_at >= 0.0 && !stalled && t >= stall_at) {
      stalled = true;
      std::this_thread::sleep_for(std::chrono::duration<double>(stall_for));
      after_stall = true;
      continue;
    }
    const tankside::core::SourceItem item = source.next(50ms);
    if (item.kind != tankside::core::SourceItem::Kind::kEvent) continue;
    const auto& event = *item.event;
    if (const auto* h = std::get_if<tankside::core::HeadingMeasurement>(&event)) {
      ++headings;
      if (last_heading && h->header.sequence != *last_heading + 1) consumer_gaps += h->header.sequence - *last_heading - 1;
      last_heading = h->header.sequence;
    }
    const bool is_forward = std::holds_alternative<tankside::core::ForwardFrame>(event);
    const bool is_down = std::holds_alternative<tankside::core::DownwardFrame>(event);
    if (is_forward || is_down) {
      (is_forward ? forward : downward)++;
      const auto clock = source.link().health().clock;
      const std::int64_t offset = clock ? clock->offset_ns : 0;
      const double age =
          static_cast<double>(tankside::net::VehicleLink::nowNs() -
                              (tankside::core::headerOf(event).capture.nanoseconds() - offset)) * 1e-6;
      ages_ms.push_back(age);
      if (after_stall) {
        age_after_stall_ms = age;
        after_stall = false;
      }
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const tankside::net::LinkHealth h = source.link().health();
  std::uint64_t link_heading_gaps = 0;
  for (const auto& s : h.streams) {
    if (s.topic == "/compass/heading") link_heading_gaps = s.gaps;
  }
  const tankside::core::SourceStatus status = source.status();
  nlohmann::json result = {
      {"seconds", elapsed},
      {"headings", {{"received", headings}, {"consumer_gaps", consumer_gaps}, {"link_gaps", link_heading_gaps}}},
      {"frames",
       {{"forward", forward}, {"downward", downward}, {"dropped", status.dropped_frames},
        {"forward_rate_hz", static_cast<double>(forward) / elapsed},
        {"downward_rate_hz", static_cast<double>(downward) / elapsed}}},
      {"frame_age_ms", {{"median", percentile(ages_ms, 0.5)}, {"p99", percentile(ages_ms, 0.99)},
                        {"max", percentile(ages_ms, 1.0)}}},
      {"first_frame_age_after_stall_ms", age_after_stall_ms},
      {"queue_overflows", status.queue_overflows},
      {"malformed", h.malformed},
      {"link_losses", h.link_losses},
      {"clock_offset_ms", h.clock ? static_cast<double>(h.clock->offset_ns) * 1e-6 : 0.0},
      {"clock_uncertainty_ms", h.clock ? static_cast<double>(h.clock->uncertainty_ns) * 1e-6 : -1.0}};
  std::cout << result.dump(1) << "\n";
  vehicle.signal(SIGTERM);
  vehicle.wait(10s);
  const bool ok = consumer_gaps == 0 && link_heading_gaps == 0 && status.queue_overflows == 0 && headings > 0;
  return ok ? 0 : 1;
}
