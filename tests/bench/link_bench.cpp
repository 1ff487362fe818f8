// The vehicle link on loopback (issue 13's figure): two 640x480 JPEG streams at 30 Hz plus
// 20 Hz headings from a VehicleServer to a VehicleLink over real TCP sockets; the added
// latency from publishing a frame to the decoded frame in the consumer's mailbox (taken by a
// consumer waiting on the mailbox, so the consumer's wake-up is included). Baseline in the
// same run: decoding one such JPEG in-process, which the link must do as well.
//
//   build/release/tests/bench/bench_link --benchmark_counters_tabular=true
// The latency runs from just before the message is built and published (its timestamp) to
// the consumer holding the decoded frame.
// Counters: latency_median_ms, latency_p99_ms, latency_max_ms over all frames of both
// streams; frames, frames_dropped, headings_sent, headings_received (must be equal).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "foxglove/CompressedImage.pb.h"
#include "tankside/core/log/event_codec.h"
#include "tankside/net/vehicle_link.h"
#include "tankside/net/vehicle_server.h"

namespace {

using namespace std::chrono_literals;

cv::Mat testImage(int seed) {
  cv::Mat image(480, 640, CV_8UC3);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(image, cv::RNG::UNIFORM, 40, 200);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 3.0);
  cv::line(image, {0, 200}, {639, 210}, cv::Scalar(0, 255, 0), 3);
  cv::line(image, {0, 280}, {639, 270}, cv::Scalar(0, 255, 0), 3);
  return image;
}

// The frame as the vehicle sends it, stamped now: JPEG-encoded once, the message built anew
// for each publication (the data is copied, as a vehicle does per frame).
foxglove::CompressedImage jpegMessage(const cv::Mat& image, bool forward) {
  tankside::core::EventHeader header;
  const tankside::core::log::EncodedEvent e =
      forward ? tankside::core::log::encodeEvent(tankside::core::ForwardFrame{header, image})
              : tankside::core::log::encodeEvent(tankside::core::DownwardFrame{header, image});
  foxglove::CompressedImage m;
  m.ParseFromString(e.data);
  return m;
}

std::string stampedNow(foxglove::CompressedImage& m) {
  const std::int64_t now = tankside::net::VehicleServer::nowNs();
  m.mutable_timestamp()->set_seconds(now / 1'000'000'000);
  m.mutable_timestamp()->set_nanos(static_cast<std::int32_t>(now % 1'000'000'000));
  return m.SerializeAsString();
}

void BM_JpegDecodeBaseline(benchmark::State& state) {
  std::vector<uchar> bytes;
  cv::imencode(".jpg", testImage(1), bytes, {cv::IMWRITE_JPEG_QUALITY, 90});
  for (auto _ : state) {
    cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_COLOR);
    benchmark::DoNotOptimize(decoded.data);
  }
  state.counters["jpeg_kB"] = static_cast<double>(bytes.size()) / 1024.0;
}
BENCHMARK(BM_JpegDecodeBaseline)->Unit(benchmark::kMillisecond);

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

void BM_LinkTwoCamerasAndHeadings(benchmark::State& state) {
  const double seconds = static_cast<double>(state.range(0));
  foxglove::CompressedImage forward_message = jpegMessage(testImage(1), true);
  foxglove::CompressedImage down_message = jpegMessage(testImage(2), false);
  for (auto _ : state) {
    tankside::net::VehicleServerOptions server_options;
    server_options.bind = {"127.0.0.1", 5690};
    tankside::net::VehicleServer server(server_options);
    tankside::net::VehicleLinkOptions link_options;
    link_options.vehicle = {"127.0.0.1", 5690};
    link_options.station_name = "bench";
    tankside::net::VehicleLink link(link_options);
    link.start();
    while (!link.health().connected) std::this_thread::sleep_for(10ms);
    std::this_thread::sleep_for(300ms);

    std::atomic<bool> stop{false};
    std::vector<double> latencies_ms;
    std::uint64_t headings_received = 0;
    std::thread consumer([&] {
      while (!stop) {
        const auto seen = link.signal().generation();
        bool any = false;
        for (bool forward : {true, false}) {
          std::optional<tankside::core::Stamp> capture;
          if (forward) {
            if (auto f = link.takeForwardFrame()) capture = f->header.capture;
          } else {
            if (auto f = link.takeDownwardFrame()) capture = f->header.capture;
          }
          if (capture) {
            any = true;
            latencies_ms.push_back(static_cast<double>(tankside::net::VehicleLink::nowNs() - capture->nanoseconds()) *
                                   1e-6);
          }
        }
        while (auto e = link.popEvent()) {
          any = true;
          if (std::holds_alternative<tankside::core::HeadingMeasurement>(*e)) ++headings_received;
        }
        if (!any) link.signal().waitChanged(seen, 20ms);
      }
    });
    // The publisher: frames carry their publish time as the capture stamp (the payload's own
    // timestamp is not read by the latency figure).
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    std::uint64_t frames = 0, headings_sent = 0;
    std::int64_t k_forward = 0, k_down = 0, k_heading = 0;
    while (Clock::now() - start < std::chrono::duration<double>(seconds)) {
      const double t = std::chrono::duration<double>(Clock::now() - start).count();
      if (t >= static_cast<double>(k_forward) / 30.0) {
        std::string payload = stampedNow(forward_message);
        server.publishSerialized("/forward_camera/image", "foxglove.CompressedImage", std::move(payload),
                                 tankside::net::VehicleServer::nowNs());
        ++k_forward;
        ++frames;
      }
      if (t >= (static_cast<double>(k_down) + 0.5) / 30.0) {
        std::string payload = stampedNow(down_message);
        server.publishSerialized("/downward_camera/image", "foxglove.CompressedImage", std::move(payload),
                                 tankside::net::VehicleServer::nowNs());
        ++k_down;
        ++frames;
      }
      if (t >= static_cast<double>(k_heading) / 20.0) {
        tankside::core::HeadingMeasurement h;
        h.header.capture = tankside::core::Stamp::fromNanoseconds(tankside::net::VehicleServer::nowNs());
        h.heading_rad = 0.1;
        server.publishEvent(h);
        ++k_heading;
        ++headings_sent;
      }
      std::this_thread::sleep_for(1ms);
    }
    std::this_thread::sleep_for(500ms);
    stop = true;
    consumer.join();
    const tankside::net::LinkHealth h = link.health();
    state.counters["latency_median_ms"] = percentile(latencies_ms, 0.5);
    state.counters["latency_p99_ms"] = percentile(latencies_ms, 0.99);
    state.counters["latency_max_ms"] = percentile(latencies_ms, 1.0);
    state.counters["frames"] = static_cast<double>(frames);
    state.counters["frames_taken"] = static_cast<double>(latencies_ms.size());
    state.counters["frames_dropped"] = static_cast<double>(h.frames_dropped);
    state.counters["headings_sent"] = static_cast<double>(headings_sent);
    state.counters["headings_received"] = static_cast<double>(headings_received);
  }
}
BENCHMARK(BM_LinkTwoCamerasAndHeadings)->Arg(10)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
