#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "foxglove/CompressedImage.pb.h"
#include "subcommands.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_reader.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/log/rblog_writer.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli export MISSION.mcap --frames DIR [--channel TOPIC]\n"
    "       tankside-cli export MISSION.mcap --rblog OUT.rblog\n\n"
    "--frames writes the images of one camera channel (default /forward_camera/image) as they\n"
    "are stored, one file per frame: DIR/<index>_<log time ns>.jpg|png.\n"
    "--rblog writes odometry, headings, landmark sightings, laser scans and ground truth as a\n"
    "range-bearing text log, ordered by capture time.\n"
    "Prints {\"written\",\"skipped\",\"problems\"} as JSON.\n";

nlohmann::json problemList(const std::vector<core::log::McapProblem>& problems) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : problems) list.push_back(p.toString());
  return list;
}

int exportFrames(const core::log::McapReader& reader, const std::string& dir,
                 const std::string& topic, std::ostream& out, std::ostream& err) {
  const core::log::McapChannel* channel = reader.channelByTopic(topic);
  const core::log::McapSchema* schema = channel ? reader.schemaOf(*channel) : nullptr;
  if (schema == nullptr || schema->name != "foxglove.CompressedImage") {
    err << "tankside-cli export: " << topic << " is not an image channel of this log\n";
    return kExitBadInput;
  }
  std::filesystem::create_directories(dir);
  core::log::McapReadOptions options;
  options.topics = {topic};
  std::uint64_t written = 0;
  std::uint64_t skipped = 0;
  std::vector<core::log::McapProblem> problems;
  const core::log::McapReadReport report =
      reader.readMessages(options, [&](const core::log::McapMessageView& m) {
        foxglove::CompressedImage image;
        if (m.size > INT32_MAX || !image.ParseFromArray(m.data, static_cast<int>(m.size))) {
          ++skipped;
          problems.push_back({m.source_offset, "image at log time " +
                                                   std::to_string(m.header.log_time_ns) +
                                                   " ns does not parse; skipped"});
          return true;
        }
        const std::string extension = image.format() == "png" ? ".png" : ".jpg";
        char name[64];
        std::snprintf(name, sizeof name, "%06llu_%llu", static_cast<unsigned long long>(written),
                      static_cast<unsigned long long>(m.header.log_time_ns));
        const std::filesystem::path path = std::filesystem::path(dir) / (name + extension);
        std::ofstream file(path, std::ios::binary);
        file.write(image.data().data(), static_cast<std::streamsize>(image.data().size()));
        if (!file) throw std::runtime_error(path.string() + ": cannot write");
        ++written;
        return true;
      });
  problems.insert(problems.begin(), report.problems.begin(), report.problems.end());
  out << nlohmann::json{{"channel", topic}, {"directory", dir}, {"written", written},
                        {"skipped", skipped}, {"problems", problemList(problems)}}
             .dump()
      << "\n";
  return kExitOk;
}

int exportRblog(const core::log::McapReader& reader, const std::string& path, std::ostream& out) {
  // Images are neither decoded nor exported: rblog has no record for them.
  core::log::McapReadOptions options;
  for (const auto& [id, channel] : reader.index().channels) {
    if (channel.topic != core::log::kForwardImageTopic &&
        channel.topic != core::log::kDownwardImageTopic) {
      options.topics.push_back(channel.topic);
    }
  }
  std::vector<core::SensorEvent> events;
  core::log::MissionReadReport report;
  if (!options.topics.empty()) {
    report = core::log::readSensorEvents(reader, options, [&](core::SensorEvent&& e) {
      events.push_back(std::move(e));
      return true;
    });
  }
  // rblog time never goes backwards; the log is in receive order, the text log in capture order.
  std::stable_sort(events.begin(), events.end(), core::capturedBefore);
  std::ofstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot create");
  core::RblogWriter writer(file, {"exported from a Tankside mission log"});
  std::uint64_t written = 0;
  std::map<std::string, std::uint64_t> skipped;
  for (const core::SensorEvent& e : events) {
    if (writer.write(e)) {
      ++written;
    } else {
      ++skipped[core::eventKindName(e)];
    }
  }
  file.close();
  if (!file) throw std::runtime_error(path + ": write failed");
  out << nlohmann::json{{"rblog", path}, {"written", written}, {"skipped", skipped},
                        {"problems", problemList(report.problems)}}
             .dump()
      << "\n";
  return kExitOk;
}

}  // namespace

int runExportCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine command_line("export", {{"--frames", true, false},
                                      {"--channel", true, false},
                                      {"--rblog", true, false}});
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(1, 1, "one mission log");
  if (command_line.has("--frames") == command_line.has("--rblog")) {
    throw UsageError("export: give exactly one of --frames DIR and --rblog OUT.rblog");
  }
  if (command_line.has("--channel") && !command_line.has("--frames")) {
    throw UsageError("export: --channel goes with --frames");
  }
  const std::string& path = command_line.positionals()[0];
  std::unique_ptr<core::log::McapReader> reader;
  try {
    reader = std::make_unique<core::log::McapReader>(core::log::McapReader::open(path));
  } catch (const std::exception& e) {
    err << "tankside-cli export: " << path << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  if (const auto dir = command_line.value("--frames")) {
    return exportFrames(*reader, *dir,
                        command_line.value("--channel").value_or(core::log::kForwardImageTopic),
                        out, err);
  }
  return exportRblog(*reader, *command_line.value("--rblog"), out);
}

}  // namespace tankside::cli
