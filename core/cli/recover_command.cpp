#include <filesystem>
#include <map>
#include <ostream>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "log_problems.h"
#include "tankside/core/model/input_file.h"
#include "tankside/core/model/output_file.h"
#include "subcommands.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mcap_writer.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli recover IN.mcap OUT.mcap [--compression zstd|lz4|none]\n\n"
    "Rewrites a mission log that was not closed properly (a recorder that was killed, a full\n"
    "disk) with a proper summary: every whole chunk, message and metadata record of IN is\n"
    "kept, in log-time order. Prints {\"messages\",\"chunks_read\",\"bytes_lost\",\"problems\"}.\n"
    "Compression defaults to that of IN's first chunk.\n";

}  // namespace

int runRecoverCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine command_line("recover", {{"--compression", true, false}});
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(2, 2, "an input and an output log");
  const std::string& in_path = command_line.positionals()[0];
  const std::string& out_path = command_line.positionals()[1];
  // Device and inode: the output is refused when it is the input through any link.
  if (core::fileIdentity(in_path) != core::FileIdentity{} &&
      core::fileIdentity(in_path) == core::fileIdentity(out_path)) {
    throw UsageError("recover: the output must not be the input");
  }

  core::log::McapReaderOptions read_options;
  read_options.force_scan = true;  // a killed recorder's summary, if any, cannot be trusted
  std::unique_ptr<core::log::McapReader> reader;
  try {
    reader = openMissionLog(in_path, read_options);
  } catch (const std::exception& e) {
    err << "tankside-cli recover: " << e.what() << "\n";
    return kExitBadInput;
  }
  const core::log::McapFileIndex& index = reader->index();

  core::log::McapWriterOptions write_options;
  write_options.profile = index.header.profile;
  const std::string compression = command_line.value("--compression").value_or(
      index.chunks.empty() ? std::string("zstd") : index.chunks.front().compression);
  const auto kind = core::log::parseCompression(compression);
  if (!kind) throw UsageError("recover: unknown compression '" + compression + "'");
  write_options.compression = *kind;

  std::vector<core::log::McapProblem> problems = reader->problems();
  // Written beside OUT and renamed into place when whole: a failure leaves OUT as it was.
  core::OutputFile output(out_path, {in_path}, "recovered log");
  core::log::McapWriter writer(output.temporaryPath().string(), write_options);
  for (const core::log::McapMetadata& m : reader->readMetadata(&problems)) writer.writeMetadata(m);
  std::map<std::uint16_t, std::uint16_t> schema_ids;
  for (const auto& [id, schema] : index.schemas) {
    schema_ids[id] = writer.addSchema(schema.name, schema.encoding, schema.data);
  }
  std::map<std::uint16_t, std::uint16_t> channel_ids;
  for (const auto& [id, channel] : index.channels) {
    const auto schema = schema_ids.find(channel.schema_id);
    channel_ids[id] = writer.addChannel(channel.topic, channel.message_encoding,
                                        schema == schema_ids.end() ? 0 : schema->second,
                                        channel.metadata);
  }
  const core::log::McapReadReport report =
      reader->readMessages({}, [&](const core::log::McapMessageView& m) {
        writer.writeMessage(channel_ids.at(m.channel->id), m.header.sequence, m.header.log_time_ns,
                            m.header.publish_time_ns, m.data, m.size);
        return true;
      });
  writer.close();
  output.commit();
  problems.insert(problems.end(), report.problems.begin(), report.problems.end());

  nlohmann::json problem_list = nlohmann::json::array();
  for (const auto& p : problems) problem_list.push_back(p.toString());
  out << nlohmann::json{{"input", in_path},
                        {"output", out_path},
                        {"messages", report.messages},
                        {"chunks_read", report.chunks_read},
                        // After a data-end record come the summary and footer: not data.
                        {"bytes_lost", index.data_end_found ? 0 : reader->fileSize() - index.readable_end},
                        {"problems", problem_list}}
             .dump()
      << "\n";
  printProblems("recover", in_path, problems, err);
  return kExitOk;
}

}  // namespace tankside::cli
