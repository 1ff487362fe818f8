// Mission-log figures (issue 4): lz4 write throughput, `info` and seeking on a 1 GB log, and
// the CPU cost of recording two 30 Hz 640x480 JPEG streams plus headings.
//
//   build/release/tests/bench/bench_mcap --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one command line)
//
// The 1 GB log is generated once in the system's temporary directory (never in the tree) and
// deleted when the program ends. BM_Seek1GB seeks in it warm (just written: in the page
// cache), BM_Seek1GBCold after dropping it from the cache before every seek.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_app.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mcap_writer.h"
#include "tankside/core/log/mission_recorder.h"

namespace {

using namespace tankside::core;
using namespace tankside::core::log;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tankside_bench_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// Camera-like payload: mostly incompressible bytes, as JPEG data is.
std::string jpegLikePayload(std::size_t size, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(size, '\0');
  for (char& c : s) c = static_cast<char>(rng());
  return s;
}

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void BM_WriteLz4(benchmark::State& state) {
  const std::string path = tempPath("write.mcap");
  const std::string frame = jpegLikePayload(50'000, 1);
  const std::string heading(40, 'h');
  std::int64_t payload = 0;
  for (auto _ : state) {
    McapWriterOptions options;
    options.compression = McapCompression::kLz4;
    McapWriter writer(path, options);
    const std::uint16_t images = writer.addChannel("/image", "protobuf", 0);
    const std::uint16_t headings = writer.addChannel("/heading", "protobuf", 0);
    std::uint64_t t = 0;
    for (int i = 0; i < 2000; ++i) {  // 100 MB
      t += 16'000'000;
      writer.writeMessage(images, 0, t, t, frame.data(), frame.size());
      writer.writeMessage(headings, 0, t, t, heading.data(), heading.size());
      payload += static_cast<std::int64_t>(frame.size() + heading.size());
    }
    writer.close();
  }
  state.SetBytesProcessed(payload);
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteLz4)->Unit(benchmark::kMillisecond)->UseRealTime();

// A 1 GB mission log: 30 Hz frames of 60 kB on two cameras and 50 Hz headings, lz4.
class GigabyteLog {
 public:
  // With the writer's default chunk size.
  static const GigabyteLog& get() {
    static const GigabyteLog log(McapWriterOptions().chunk_size_bytes);
    return log;
  }
  // With the 1 MiB chunks the writer used before: the baseline of the seek figures.
  static const GigabyteLog& withOneMebibyteChunks() {
    static const GigabyteLog log(1u << 20);
    return log;
  }
  ~GigabyteLog() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }
  std::uint64_t startNs() const { return start_ns_; }
  std::uint64_t endNs() const { return end_ns_; }

 private:
  explicit GigabyteLog(std::uint64_t chunk_size_bytes)
      : path_(tempPath("1gb_" + std::to_string(chunk_size_bytes) + ".mcap")) {
    McapWriterOptions options;
    options.compression = McapCompression::kLz4;
    options.chunk_size_bytes = chunk_size_bytes;
    McapWriter writer(path_, options);
    const std::uint16_t forward = writer.addChannel("/forward_camera/image", "protobuf", 0);
    const std::uint16_t downward = writer.addChannel("/downward_camera/image", "protobuf", 0);
    const std::uint16_t heading = writer.addChannel("/compass/heading", "protobuf", 0);
    const std::string frame = jpegLikePayload(60'000, 2);
    const std::string compass(40, 'c');
    start_ns_ = 1'000'000'000;
    std::uint64_t t = start_ns_;
    std::uint32_t n = 0;
    while (writer.bytesWritten() < (1ull << 30)) {
      t += 33'333'333;
      writer.writeMessage(forward, n, t, t, frame.data(), frame.size());
      writer.writeMessage(downward, n, t + 1'000'000, t, frame.data(), frame.size());
      writer.writeMessage(heading, n, t + 2'000'000, t, compass.data(), compass.size());
      ++n;
    }
    end_ns_ = t;
    writer.close();
  }
  std::string path_;
  std::uint64_t start_ns_ = 0;
  std::uint64_t end_ns_ = 0;
};

void BM_Info1GB(benchmark::State& state) {
  const GigabyteLog& log = GigabyteLog::get();
  for (auto _ : state) {
    std::ostringstream out;
    std::ostringstream err;
    const int code = tankside::cli::runCli({"info", log.path()}, out, err);
    if (code != 0) state.SkipWithError(err.str().c_str());
    benchmark::DoNotOptimize(out.str());
  }
  state.counters["file_GB"] = static_cast<double>(std::filesystem::file_size(log.path())) / 1e9;
}
BENCHMARK(BM_Info1GB)->Unit(benchmark::kMillisecond)->UseRealTime();

// A seek to a random time: the first message at or after it. Two figures, because the page
// cache decides most of it: "warm" seeks in a file that was just written (or read), as a
// scrubbing station does after the first pass; "cold" first drops the file's pages from the
// cache (posix_fadvise DONTNEED, outside the timed region), so every seek reads its chunk from
// the disk, as the first seek after opening a log does. The chunk size is the writer's
// default (McapWriterOptions::chunk_size_bytes), which bounds what one seek reads.
void seekOnce(const GigabyteLog& log, const McapReader& reader, std::mt19937_64& rng) {
  McapReadOptions seek;
  seek.start_ns = log.startNs() + rng() % (log.endNs() - log.startNs());
  std::uint64_t first = 0;
  reader.readMessages(seek, [&](const McapMessageView& m) {
    first = m.header.log_time_ns;
    return false;
  });
  benchmark::DoNotOptimize(first);
}

void dropFromPageCache(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::fdatasync(fd);
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
  ::close(fd);
}

void seekWarm(benchmark::State& state, const GigabyteLog& log) {
  const McapReader reader = McapReader::open(log.path());
  std::mt19937_64 rng(3);
  for (auto _ : state) seekOnce(log, reader, rng);
  state.SetLabel("warm page cache");
  state.counters["chunks"] = static_cast<double>(reader.index().chunks.size());
}

void seekCold(benchmark::State& state, const GigabyteLog& log) {
  const McapReader reader = McapReader::open(log.path());
  std::mt19937_64 rng(3);
  for (auto _ : state) {
    state.PauseTiming();
    dropFromPageCache(log.path());
    state.ResumeTiming();
    seekOnce(log, reader, rng);
  }
  state.SetLabel("cold: file dropped from the page cache before each seek");
}

void BM_Seek1GB(benchmark::State& state) { seekWarm(state, GigabyteLog::get()); }
BENCHMARK(BM_Seek1GB)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_Seek1GBCold(benchmark::State& state) { seekCold(state, GigabyteLog::get()); }
BENCHMARK(BM_Seek1GBCold)->Unit(benchmark::kMillisecond)->UseRealTime();
// Baseline: the same log written with the former 1 MiB chunks.
void BM_Seek1GB1MiBChunks(benchmark::State& state) { seekWarm(state, GigabyteLog::withOneMebibyteChunks()); }
BENCHMARK(BM_Seek1GB1MiBChunks)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_Seek1GB1MiBChunksCold(benchmark::State& state) { seekCold(state, GigabyteLog::withOneMebibyteChunks()); }
BENCHMARK(BM_Seek1GB1MiBChunksCold)->Unit(benchmark::kMillisecond)->UseRealTime();

// One mission second per iteration: 2 x 30 JPEG frames of 640x480 as they arrive from the
// link (already encoded), 50 headings. Reports the recorder's CPU time per mission second.
void BM_RecordTwoJpegStreamsCpu(benchmark::State& state) {
  cv::Mat image(480, 640, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(image, image, {9, 9}, 3.0);  // a textured floor, not pure noise
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
  const std::string path = tempPath("record.mcap");
  MissionRecorder recorder(path, {});
  std::uint64_t second = 0;
  double cpu_s = 0.0;
  for (auto _ : state) {
    const double cpu_start = processCpuSeconds();
    for (int i = 0; i < 50; ++i) {
      EventHeader h;
      h.capture = Stamp::fromNanoseconds(static_cast<std::int64_t>(second * 1'000'000'000 + i * 20'000'000));
      h.receive = h.capture + 3'000'000;
      if (i < 30) {
        recorder.recordCompressedImage(true, h, "jpeg", jpeg.data(), jpeg.size());
        recorder.recordCompressedImage(false, h, "jpeg", jpeg.data(), jpeg.size());
      }
      recorder.record(HeadingMeasurement{h, 0.01 * i, 0.0});
    }
    cpu_s += processCpuSeconds() - cpu_start;
    ++second;
  }
  recorder.close();
  state.counters["jpeg_kB"] = static_cast<double>(jpeg.size()) / 1e3;
  state.counters["cpu_percent_of_one_core"] = 100.0 * cpu_s / static_cast<double>(second);
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecordTwoJpegStreamsCpu)->Unit(benchmark::kMillisecond)->Iterations(30);

}  // namespace

BENCHMARK_MAIN();
