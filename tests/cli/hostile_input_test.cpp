// tankside-cli against hostile inputs: logs cut short or corrupt in every chunk, outputs that
// are the inputs (by name, symlink or hard link), NaN readings, files that are not files.
// Each case names the class of input it stands for; the fixes are for the class.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_recorder.h"

namespace tankside::cli {
namespace {

namespace fs = std::filesystem;

core::EventHeader at(double t, std::uint64_t sequence) {
  core::EventHeader h;
  h.capture = core::Stamp::fromSeconds(t);
  h.receive = core::Stamp::fromSeconds(t + 0.01);
  h.sequence = sequence;
  return h;
}

// Headings, velocities and truth over 6 s, in several chunks; `nan_heading_at` (an index)
// records one NaN compass reading there.
void recordMission(const fs::path& path, int nan_heading_at = -1) {
  core::log::MissionRecorderOptions options;
  options.writer.chunk_size_bytes = 2048;
  core::log::MissionRecorder recorder(path.string(), {}, options);
  for (int i = 0; i < 60; ++i) {
    const double t = 1.0 + 0.1 * i;
    const double heading = i == nan_heading_at ? std::nan("") : 0.01 * i;
    const auto s = static_cast<std::uint64_t>(i);
    ASSERT_TRUE(recorder.record(core::HeadingMeasurement{at(t, s), heading, 0.0}).written);
    ASSERT_TRUE(recorder.record(core::VelocityOdometry{at(t + 0.05, s), 0.2, 0.01}).written);
    ASSERT_TRUE(recorder.record(core::GroundTruthPose{at(t + 0.06, s), core::Pose2(0.02 * i, 0.0, 0.01 * i)}).written);
  }
}

std::string bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

nlohmann::json jsonOf(const Result& r) {
  return r.out.empty() ? nlohmann::json() : nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
}

TEST(HostileCli, ExportNeverWritesOverItsLogByNameSymlinkOrHardLink) {
  const fs::path dir = freshDirectory("hostile-export-self");
  const fs::path log = dir / "m.mcap";
  recordMission(log);
  fs::create_symlink(log, dir / "link.rblog");
  fs::create_hard_link(log, dir / "twin.rblog");
  const std::string before = bytesOf(log);
  for (const fs::path& out : {log, dir / "link.rblog", dir / "twin.rblog"}) {
    const Result r = run({"export", log.string(), "--rblog", out.string()});
    EXPECT_NE(r.code, 0) << out;
    EXPECT_NE(r.err.find("refusing to overwrite"), std::string::npos) << r.err;
    EXPECT_EQ(bytesOf(log), before) << out << " destroyed the log";
  }
  // The log given through its link is still the same file.
  EXPECT_NE(run({"export", (dir / "link.rblog").string(), "--rblog", log.string()}).code, 0);
  EXPECT_EQ(bytesOf(log), before);
}

TEST(HostileCli, OutputsOfSlamAndParamsNeverOverwriteInputs) {
  const fs::path dir = freshDirectory("hostile-outputs");
  const fs::path log = dir / "in.rblog";
  writeBytes(log, "# rblog 1\n0 truth 0 0 0\n0.1 odom_vw 0.1 0\n0.2 odom_vw 0.1 0\n");
  const std::string before = bytesOf(log);
  fs::create_symlink(log, dir / "alias.csv");
  for (const char* option : {"--trajectory", "--map"}) {
    const Result r = run({"slam", log.string(), "--filter", "ekf", option, (dir / "alias.csv").string()});
    EXPECT_EQ(r.code, 1) << option << ": " << r.err;
    EXPECT_NE(r.err.find("refusing to overwrite"), std::string::npos) << r.err;
  }
  EXPECT_EQ(bytesOf(log), before);

  const fs::path preset = dir / "p.yaml";
  writeBytes(preset, "laser.segments: 11\n");
  const Result r = run({"params", "--params", preset.string(), "--save", preset.string()});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(bytesOf(preset), "laser.segments: 11\n");
}

TEST(HostileCli, ALogCutInHalfIsExportedWithWhatWasLostReported) {
  const fs::path dir = freshDirectory("hostile-cut");
  const fs::path log = dir / "m.mcap";
  recordMission(log);
  const std::string whole = bytesOf(log);
  writeBytes(log, whole.substr(0, whole.size() / 2));
  const Result r = run({"export", log.string(), "--rblog", (dir / "out.rblog").string()});
  ASSERT_EQ(r.code, 0) << r.err;  // half the log is still worth having
  const auto json = jsonOf(r);
  ASSERT_FALSE(json.at("problems").empty()) << r.out;
  EXPECT_GT(json.at("written").get<int>(), 0);
  EXPECT_NE(r.err.find("problem"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cut short"), std::string::npos) << r.err;
}

TEST(HostileCli, ALogWhoseEveryChunkIsCorruptIsBadInputForEveryReader) {
  const fs::path dir = freshDirectory("hostile-crc");
  const fs::path log = dir / "m.mcap";
  recordMission(log);
  std::string bytes = bytesOf(log);
  {
    const auto reader = core::log::McapReader::open(log.string());
    ASSERT_GT(reader.index().chunks.size(), 3u);
    for (const auto& chunk : reader.index().chunks) {
      bytes[chunk.chunk_start_offset + chunk.chunk_length / 2 + 20] ^= 0x5a;
    }
  }
  writeBytes(log, bytes);
  const fs::path rblog = dir / "out.rblog";
  writeBytes(rblog, "keep me\n");
  const Result e = run({"export", log.string(), "--rblog", rblog.string()});
  EXPECT_EQ(e.code, 1) << e.out << e.err;
  EXPECT_FALSE(jsonOf(e).at("problems").empty()) << e.out;
  EXPECT_NE(e.err.find("no sensor event could be read"), std::string::npos) << e.err;
  EXPECT_EQ(bytesOf(rblog), "keep me\n");  // a failed export leaves the old file as it was

  const Result s = run({"slam", log.string(), "--filter", "ekf"});
  EXPECT_EQ(s.code, 1) << s.err;
  EXPECT_FALSE(jsonOf(s).at("problems").empty()) << s.out;
  const Result d = run({"deadreckon", log.string()});
  EXPECT_NE(d.code, 0) << d.err;
}

TEST(HostileCli, ANanCompassReadingIsSkippedCountedAndNeverExported) {
  const fs::path dir = freshDirectory("hostile-nan");
  const fs::path log = dir / "m.mcap";
  recordMission(log, 17);
  const Result s = run({"slam", log.string(), "--filter", "ekf"});
  ASSERT_EQ(s.code, 0) << s.err;
  const auto json = jsonOf(s);
  EXPECT_EQ(json.at("compass").at("readings"), 59);
  ASSERT_EQ(json.at("problems").size(), 1u) << s.out;
  EXPECT_NE(json.at("problems")[0].get<std::string>().find("heading_rad nan is not finite"), std::string::npos);
  EXPECT_TRUE(std::isfinite(json.at("ate_rmse_m").get<double>()));

  const fs::path rblog = dir / "m.rblog";
  const Result e = run({"export", log.string(), "--rblog", rblog.string()});
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_EQ(bytesOf(rblog).find("nan"), std::string::npos);
  EXPECT_EQ(jsonOf(e).at("undecodable"), 1);
  // And what was exported is a log that slam reads.
  EXPECT_EQ(run({"slam", rblog.string(), "--filter", "ekf"}).code, 0);
}

TEST(HostileCli, FifosDevicesAndDirectoriesAreRefusedAsLogsPresetsAndCalibrations) {
  const fs::path dir = freshDirectory("hostile-special");
  const fs::path fifo = dir / "pipe.mcap";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path fifo_rblog = dir / "pipe.rblog";
  ASSERT_EQ(::mkfifo(fifo_rblog.c_str(), 0600), 0);
  const fs::path folder = dir / "folder.mcap";
  fs::create_directories(folder);
  const std::vector<std::vector<std::string>> commands = {
      {"info", fifo.string()},
      {"info", "/dev/zero"},
      {"info", folder.string()},
      {"export", fifo.string(), "--rblog", (dir / "x.rblog").string()},
      {"slam", fifo.string(), "--filter", "ekf"},
      {"slam", fifo_rblog.string(), "--filter", "ekf"},
      {"params", "--params", fifo.string()},
      {"params", "--params", "/dev/zero"},
      {"params", "--params", dir.string()},
      {"laser", fifo.string()},
      {"laser", "/dev/zero"},
      {"laser", dir.string(), "--calib", "/dev/zero"},
  };
  for (const auto& args : commands) {
    const Result r = run(args);  // must return at once: nothing blocks on a FIFO
    EXPECT_EQ(r.code, 1) << args[0] << " " << args[1] << ": " << r.err;
    const bool named = r.err.find("regular file") != std::string::npos ||
                       r.err.find("FIFO") != std::string::npos || r.err.find("directory") != std::string::npos;
    EXPECT_TRUE(named) << args[0] << " " << args[1] << ": " << r.err;
  }
}

TEST(HostileCli, AReasonNamesThePathOnce) {
  const std::string missing = "/nonexistent/dir/mission.mcap";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", missing}, {"export", missing, "--rblog", "/tmp/x.rblog"},
        {"slam", missing, "--filter", "ekf"}, {"deadreckon", missing}}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 1) << args[0];
    const auto first = r.err.find(missing);
    ASSERT_NE(first, std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(missing, first + 1), std::string::npos) << args[0] << ": " << r.err;
  }
}

TEST(HostileCli, AbsurdOdometryInATextLogIsBlamedOnItsLine) {
  const fs::path dir = freshDirectory("hostile-odometry");
  const fs::path log = dir / "in.rblog";
  writeBytes(log, "# rblog 1\n0 heading 0.1\n0.1 odom_vw 1e300 0\n0.2 heading 0.1\n");
  const Result r = run({"slam", log.string(), "--filter", "ekf"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(log.string() + ":3: odom_vw: forward_mps"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 200u + log.string().size());
}

TEST(HostileCli, TensOfThousandsOfLandmarkIdsStopAtTheMapLimit) {
  const fs::path dir = freshDirectory("hostile-ids");
  const fs::path log = dir / "ids.rblog";
  {
    std::ofstream out(log);
    out << "# rblog 1\n";
    for (int i = 0; i < 1200; ++i) out << 0.01 * i << " landmark 2.0 0.1 " << 10 * i << "\n";
  }
  // The limit is the filter's own ekf.max_landmarks (2000 by default), here 1000.
  const Result r = run({"slam", log.string(), "--filter", "ekf", "--known-ids", "--set", "ekf.max_landmarks=1000"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = jsonOf(r);
  EXPECT_LE(json.at("landmarks").get<int>(), 1000);
  EXPECT_EQ(json.at("skipped").at("sightings_beyond_landmark_limit"), 200);
  EXPECT_NE(r.err.find("limit of 1000 landmarks"), std::string::npos) << r.err;
}

// A number option of the link commands that is no number, or out of range, is a usage error
// naming the command, the option and what it takes (checked before any socket opens).
TEST(HostileCli, LinkCommandsNameTheNumberTheyRefuse) {
  const struct {
    std::vector<std::string> args;
    std::string reason;
  } cases[] = {
      {{"vehicle", "--sim", "--exit-after", "soon"}, "vehicle: --exit-after 'soon' is not a number in (0, 1000000000]"},
      {{"vehicle", "--sim", "--exit-after", "-3"}, "vehicle: --exit-after '-3' is not a number in (0, 1000000000]"},
      {{"pilot", "--connect", "127.0.0.1:1", "--surge", "x"}, "pilot: --surge 'x' is not a number in [-1, 1]"},
      {{"pilot", "--connect", "127.0.0.1:1", "--yaw-rate", "2"}, "pilot: --yaw-rate '2' is not a number in [-1, 1]"},
      {{"pilot", "--connect", "127.0.0.1:1", "--duration", "nan"}, "pilot: --duration 'nan' is not a number in (0, 1000000]"},
      {{"record", "--connect", "127.0.0.1:1", "--out", "/tmp/never.mcap", "--wait", "1s"},
       "record: --wait '1s' is not a number in (0, 1000000]"},
      {{"vehicle", "--forward-camera", "0", "--down-camera", "1", "--compass", "/dev/null", "--baud", "fast"},
       "vehicle: --baud 'fast' is not a whole number in [1, 4000000]"},
  };
  for (const auto& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(c.reason), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists("/tmp/never.mcap"));
}

}  // namespace
}  // namespace tankside::cli
