#include <algorithm>
#include <ostream>
#include <set>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "log_problems.h"
#include "subcommands.h"
#include "tankside/core/log/mcap_reader.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli info MISSION.mcap [--scan]\n\n"
    "Describes a mission log as JSON:\n"
    "{\"file\",\"size_bytes\",\"summary_present\",\"profile\",\"library\",\"compression\":[..],\n"
    " \"chunks\",\"messages\",\"start_ns\",\"end_ns\",\"duration_s\",\n"
    " \"channels\":[{\"id\",\"topic\",\"schema\",\"message_encoding\",\"messages\",\"rate_hz\"}],\n"
    " \"metadata\":[names],\"problems\":[\"offset N: ...\"]}\n"
    "With a summary only the summary is read (instant at any size); without one, or with\n"
    "--scan, the whole file is scanned and checked. Problems do not change the exit status;\n"
    "a file that is not MCAP at all exits 1. Problems are also listed on stderr.\n";

}  // namespace

int runInfoCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine command_line("info", {{"--scan", false, false}});
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(1, 1, "one mission log");
  const std::string& path = command_line.positionals()[0];

  core::log::McapReaderOptions options;
  options.force_scan = command_line.has("--scan");
  std::unique_ptr<core::log::McapReader> reader;
  try {
    reader = openMissionLog(path, options);
  } catch (const std::exception& e) {
    err << "tankside-cli info: " << e.what() << "\n";
    return kExitBadInput;
  }
  const core::log::McapFileIndex& index = reader->index();
  const core::log::McapStatistics& stats = reader->statistics();

  std::set<std::string> compression;
  for (const auto& chunk : index.chunks) compression.insert(chunk.compression.empty() ? "none" : chunk.compression);
  const std::uint64_t span_ns =
      stats.message_count > 0 ? stats.message_end_time_ns - stats.message_start_time_ns : 0;
  const double duration_s = static_cast<double>(span_ns) * 1e-9;

  nlohmann::json channels = nlohmann::json::array();
  for (const auto& [id, channel] : index.channels) {
    const auto count_it = stats.channel_message_counts.find(id);
    const std::uint64_t count = count_it == stats.channel_message_counts.end() ? 0 : count_it->second;
    const core::log::McapSchema* schema = reader->schemaOf(channel);
    channels.push_back({{"id", id},
                        {"topic", channel.topic},
                        {"schema", schema != nullptr ? schema->name : ""},
                        {"message_encoding", channel.message_encoding},
                        {"messages", count},
                        {"rate_hz", duration_s > 0
                                        ? nlohmann::json(static_cast<double>(count) / duration_s)
                                        : nlohmann::json(nullptr)}});
  }
  nlohmann::json metadata = nlohmann::json::array();
  for (const auto& m : index.metadata) metadata.push_back(m.name);
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& p : reader->problems()) problems.push_back(p.toString());

  nlohmann::json result = {{"file", path},
                           {"size_bytes", reader->fileSize()},
                           {"summary_present", reader->hasSummary()},
                           {"scanned", index.scanned},
                           {"profile", index.header.profile},
                           {"library", index.header.library},
                           {"compression", std::vector<std::string>(compression.begin(), compression.end())},
                           {"chunks", index.chunks.size()},
                           {"messages", stats.message_count},
                           {"start_ns", stats.message_start_time_ns},
                           {"end_ns", stats.message_end_time_ns},
                           {"duration_s", duration_s},
                           {"channels", channels},
                           {"metadata", metadata},
                           {"problems", problems}};
  if (index.data_crc_ok) result["data_crc_ok"] = *index.data_crc_ok;
  out << result.dump() << "\n";
  printProblems("info", path, reader->problems(), err);
  return kExitOk;
}

}  // namespace tankside::cli
