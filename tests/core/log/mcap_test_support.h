#pragma once
// Helpers shared by the MCAP tests: temporary files and small synthetic logs.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "tankside/core/log/mcap_writer.h"

namespace tankside::core::log::testing {

// A file path in a fresh temporary directory, removed with the object.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("tankside_mcap_test_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::vector<std::uint8_t> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void writeAll(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

struct WrittenMessage {
  std::string topic;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::string data;
};

// Writes `count` messages round-robin on topics "/a", "/b", "/c", 10 ms apart, with payloads of
// pseudo-random length and content (fixed seed). Returns what was written, in write order.
inline std::vector<WrittenMessage> writeSyntheticLog(const std::string& path,
                                                     McapWriterOptions options, int count,
                                                     std::size_t max_payload = 300) {
  std::mt19937 rng(42);
  McapWriter writer(path, options);
  const std::uint16_t schema = writer.addSchema("test.Blob", "", "");
  const std::vector<std::string> topics = {"/a", "/b", "/c"};
  std::vector<std::uint16_t> channels;
  for (const std::string& t : topics) channels.push_back(writer.addChannel(t, "raw", schema));
  writer.writeMetadata({"mission", {{"vehicle", "test tank"}}});
  std::vector<WrittenMessage> written;
  for (int i = 0; i < count; ++i) {
    WrittenMessage m;
    const std::size_t c = static_cast<std::size_t>(i) % topics.size();
    m.topic = topics[c];
    m.sequence = static_cast<std::uint32_t>(i / 3);
    m.log_time_ns = 1'000'000'000ull + static_cast<std::uint64_t>(i) * 10'000'000ull;
    m.publish_time_ns = m.log_time_ns - 1'000;
    m.data.resize(rng() % max_payload);
    for (char& ch : m.data) ch = static_cast<char>(rng() % 7);  // compressible
    writer.writeMessage(channels[c], m.sequence, m.log_time_ns, m.publish_time_ns, m.data.data(),
                        m.data.size());
    written.push_back(std::move(m));
  }
  writer.close();
  return written;
}

}  // namespace tankside::core::log::testing
