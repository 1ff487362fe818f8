#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "log_problems.h"
#include "tankside/core/model/output_file.h"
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
    "Prints {\"written\",\"skipped\",\"problems\"} as JSON; what was skipped and why is also\n"
    "listed on stderr. Exits 1 when nothing could be read from a damaged log. The output is\n"
    "written to a temporary file renamed into place, and never over the log itself.\n";

// Nothing was read although the log is not empty: every chunk failed, or it is cut before
// its first message. That is bad input, not an empty export.
bool nothingUsable(std::uint64_t delivered, const std::vector<core::log::McapProblem>& problems) {
  return delivered == 0 && !problems.empty();
}

int exportFrames(const core::log::McapReader& reader, const std::string& log_path,
                 const std::string& dir, const std::string& topic, std::ostream& out,
                 std::ostream& err) {
  const core::log::McapChannel* channel = reader.channelByTopic(topic);
  const core::log::McapSchema* schema = channel ? reader.schemaOf(*channel) : nullptr;
  if (schema == nullptr || schema->name != "foxglove.CompressedImage") {
    err << "tankside-cli export: " << topic << " is not an image channel of this log\n";
    return kExitBadInput;
  }
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    err << "tankside-cli export: " << dir << ": --frames must name a directory, this is a file\n";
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
        core::writeOutputFile(path, image.data(), {log_path}, "frame");
        ++written;
        return true;
      });
  problems.insert(problems.begin(), report.problems.begin(), report.problems.end());
  problems = allProblems(reader, problems);
  out << nlohmann::json{{"channel", topic}, {"directory", dir}, {"written", written},
                        {"skipped", skipped}, {"problems", problemList(problems)}}
             .dump()
      << "\n";
  printProblems("export", log_path, problems, err);
  if (nothingUsable(written + skipped, problems)) {
    err << "tankside-cli export: " << log_path << ": no frame could be read\n";
    return kExitBadInput;
  }
  return kExitOk;
}

int exportRblog(const core::log::McapReader& reader, const std::string& log_path,
                const std::string& path, std::ostream& out, std::ostream& err) {
  // Refused before anything is read: the output must never be the log itself.
  core::OutputFile file(path, {log_path}, "rblog output");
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
  std::uint64_t written = 0;
  std::map<std::string, std::uint64_t> skipped;
  std::vector<core::log::McapProblem> problems = allProblems(reader, report.problems);
  {
    std::ofstream stream(file.temporaryPath());
    core::RblogWriter writer(stream, {"exported from a Tankside mission log"});
    for (const core::SensorEvent& e : events) {
      std::string why;
      if (writer.write(e, &why)) {
        ++written;
      } else {
        if (skipped[core::eventKindName(e)]++ == 0) {
          problems.push_back({0, std::string(core::eventKindName(e)) + " at t=" +
                                     std::to_string(core::headerOf(e).capture.seconds()) +
                                     " s not written: " + why + " (the first of its kind)"});
        }
      }
    }
    stream.close();
    if (!stream) throw std::runtime_error(path + ": write failed");
  }
  const std::uint64_t readable = report.events + report.undecodable;
  out << nlohmann::json{{"rblog", path}, {"written", written}, {"skipped", skipped},
                        {"undecodable", report.undecodable},
                        {"problems", problemList(problems)}}
             .dump()
      << "\n";
  printProblems("export", log_path, problems, err);
  if (nothingUsable(readable, problems)) {
    err << "tankside-cli export: " << log_path << ": no sensor event could be read; "
        << path << " not written\n";
    return kExitBadInput;  // `file` is dropped: nothing replaces what was at `path`
  }
  file.commit();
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
    reader = openMissionLog(path);
  } catch (const std::exception& e) {
    err << "tankside-cli export: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (const auto dir = command_line.value("--frames")) {
    return exportFrames(*reader, path, *dir,
                        command_line.value("--channel").value_or(core::log::kForwardImageTopic),
                        out, err);
  }
  return exportRblog(*reader, path, *command_line.value("--rblog"), out, err);
}

}  // namespace tankside::cli
