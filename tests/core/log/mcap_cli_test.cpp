// tankside-cli info / export / recover on real logs, including one whose recorder was killed.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_app.h"
#include "mcap_test_support.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/log/mission_topics.h"

namespace tankside::core::log {
namespace {

using testing::TempDir;

struct Result {
  int code;
  nlohmann::json json;
  std::string err;
};

Result run(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  const int code = cli::runCli(args, out, err);
  nlohmann::json json;
  if (!out.str().empty() && out.str()[0] == '{') json = nlohmann::json::parse(out.str());
  return {code, json, err.str()};
}

EventHeader at(double t, std::uint64_t sequence = 0) {
  EventHeader h;
  h.capture = Stamp::fromSeconds(t);
  h.receive = Stamp::fromSeconds(t + 0.01);
  h.sequence = sequence;
  return h;
}

void recordSmallMission(const std::string& path) {
  MissionRecorder recorder(path, {});
  cv::Mat image(32, 32, CV_8UC3, cv::Scalar(10, 200, 10));
  for (int i = 0; i < 30; ++i) {
    const double t = 1.0 + 0.1 * i;
    ASSERT_TRUE(recorder.record(HeadingMeasurement{at(t, static_cast<std::uint64_t>(i)), 0.01 * i, 0.0}).written);
    ASSERT_TRUE(recorder.record(VelocityOdometry{at(t + 0.05), 0.2, 0.01}).written);
    if (i % 3 == 0) {
      ASSERT_TRUE(recorder.record(ForwardFrame{at(t + 0.02), image}).written);
    }
  }
}

TEST(CliInfo, DescribesChannelsCountsAndRates) {
  TempDir dir;
  recordSmallMission(dir.file("m.mcap"));
  const Result r = run({"info", dir.file("m.mcap")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json.at("summary_present"), true);
  EXPECT_EQ(r.json.at("messages"), 70);
  EXPECT_EQ(r.json.at("compression"), nlohmann::json::array({"zstd"}));
  EXPECT_TRUE(r.json.at("problems").empty());
  EXPECT_NEAR(r.json.at("duration_s").get<double>(), 2.95, 1e-9);  // 1.01 s to 3.96 s
  bool found = false;
  for (const auto& c : r.json.at("channels")) {
    if (c.at("topic") == kHeadingTopic) {
      found = true;
      EXPECT_EQ(c.at("messages"), 30);
      EXPECT_EQ(c.at("schema"), "tankside.Heading");
      EXPECT_NEAR(c.at("rate_hz").get<double>(), 30 / 2.95, 1e-6);
    }
  }
  EXPECT_TRUE(found);
  const Result scanned = run({"info", dir.file("m.mcap"), "--scan"});
  ASSERT_EQ(scanned.code, 0);
  EXPECT_EQ(scanned.json.at("data_crc_ok"), true);
  EXPECT_EQ(scanned.json.at("messages"), 70);
}

TEST(CliInfo, RefusesWhatIsNotAnMcapFile) {
  TempDir dir;
  testing::writeAll(dir.file("x.mcap"), {'n', 'o', 'p', 'e', '!', '!', '!', '!', '!'});
  const Result r = run({"info", dir.file("x.mcap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not an MCAP file"), std::string::npos) << r.err;
  EXPECT_EQ(run({"info"}).code, 2);
}

TEST(CliExport, WritesTheFramesOfOneChannelAndAnRblog) {
  TempDir dir;
  recordSmallMission(dir.file("m.mcap"));
  const Result frames = run({"export", dir.file("m.mcap"), "--frames", dir.file("frames")});
  ASSERT_EQ(frames.code, 0) << frames.err;
  EXPECT_EQ(frames.json.at("written"), 10);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.file("frames"))) {
    EXPECT_EQ(entry.path().extension(), ".jpg");
    ++files;
  }
  EXPECT_EQ(files, 10u);

  const Result rblog = run({"export", dir.file("m.mcap"), "--rblog", dir.file("m.rblog")});
  ASSERT_EQ(rblog.code, 0) << rblog.err;
  EXPECT_EQ(rblog.json.at("written"), 60);
  std::ifstream in(dir.file("m.rblog"));
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# rblog 1");

  EXPECT_EQ(run({"export", dir.file("m.mcap")}).code, 2);
  EXPECT_EQ(run({"export", dir.file("m.mcap"), "--frames", dir.file("f2"), "--channel",
                 kHeadingTopic}).code, 1);
}

TEST(CliRecover, RewritesAKilledRecordingWithASummary) {
  TempDir dir;
  const std::string path = dir.file("killed.mcap");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The recorder, killed below while it is writing.
    MissionRecorderOptions options;
    options.writer.chunk_size_bytes = 16 * 1024;
    MissionRecorder recorder(path, {}, options);
    const std::string blob(3000, 'q');
    for (std::uint64_t i = 0;; ++i) {
      recorder.recordCompressedImage(true, at(1e-3 * static_cast<double>(i), i), "jpeg",
                                     blob.data(), blob.size());
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::error_code ec;
  auto size = [&] {
    const auto n = std::filesystem::file_size(path, ec);
    return ec ? 0 : n;
  };
  while (size() < 200 * 1024 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));

  const McapReader killed = McapReader::open(path);
  EXPECT_FALSE(killed.hasSummary());
  ASSERT_FALSE(killed.problems().empty());
  const std::uint64_t readable = killed.statistics().message_count;
  EXPECT_GT(readable, 50u);

  const Result r = run({"recover", path, dir.file("recovered.mcap")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json.at("messages"), readable);
  const McapReader recovered = McapReader::open(dir.file("recovered.mcap"));
  EXPECT_TRUE(recovered.hasSummary());
  EXPECT_TRUE(recovered.problems().empty());
  EXPECT_EQ(recovered.statistics().message_count, readable);
  EXPECT_EQ(recovered.readMetadata().size(), killed.readMetadata().size());
  std::uint64_t previous = 0;
  std::uint64_t count = 0;
  recovered.readMessages({}, [&](const McapMessageView& m) {
    EXPECT_GE(m.header.log_time_ns, previous);
    previous = m.header.log_time_ns;
    ++count;
    return true;
  });
  EXPECT_EQ(count, readable);

  EXPECT_EQ(run({"recover", path, path}).code, 2);
}

}  // namespace
}  // namespace tankside::core::log
