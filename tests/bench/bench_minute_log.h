#pragma once
// The benchmarks' mission log: one minute of the simulated paper-room trial (seed 2), made
// once in the system's temporary directory (never in the tree), and the same minute rewritten
// with another chunk size.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mcap_writer.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/simulated_trial.h"

namespace tankside::core {

inline constexpr double kLogSeconds = 60.0;

inline const std::string& minuteLog() {
  static const std::string path = [] {
    const std::filesystem::path p = std::filesystem::temp_directory_path() / "tankside-bench-minute.mcap";
    if (!std::filesystem::exists(p)) {
      SimOptions sim;
      sim.duration_s = kLogSeconds;
      sim.seed = 2;
      SimulatedTrial trial(loadScenarioFile(TANKSIDE_SOURCE_DIR "/resources/scenarios/paper-room.yaml"), sim);
      log::MissionRecorder recorder(p.string(), {});
      while (auto e = trial.next()) recorder.record(e->event);
      recorder.close();
    }
    return p.string();
  }();
  return path;
}

// The minute log rewritten with chunks of `chunk_bytes` (every record as it was), for the
// seek's dependence on the writer's chunk size.
inline std::string minuteLogWithChunks(std::uint64_t chunk_bytes) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("tankside-bench-minute-" + std::to_string(chunk_bytes) + ".mcap");
  if (std::filesystem::exists(p)) return p.string();
  const log::McapReader reader = log::McapReader::open(minuteLog());
  log::McapWriterOptions options;
  options.profile = reader.index().header.profile;
  options.chunk_size_bytes = chunk_bytes;
  if (!reader.index().chunks.empty()) {
    options.compression = log::parseCompression(reader.index().chunks.front().compression).value();
  }
  const std::filesystem::path partial = p.string() + ".partial";
  {
    log::McapWriter writer(partial.string(), options);
    for (const log::McapMetadata& m : reader.readMetadata()) writer.writeMetadata(m);
    std::map<std::uint16_t, std::uint16_t> schemas;
    for (const auto& [id, schema] : reader.index().schemas) {
      schemas[id] = writer.addSchema(schema.name, schema.encoding, schema.data);
    }
    std::map<std::uint16_t, std::uint16_t> channels;
    for (const auto& [id, channel] : reader.index().channels) {
      channels[id] = writer.addChannel(channel.topic, channel.message_encoding,
                                       schemas.count(channel.schema_id) ? schemas.at(channel.schema_id) : 0,
                                       channel.metadata);
    }
    reader.readMessages({}, [&](const log::McapMessageView& m) {
      writer.writeMessage(channels.at(m.channel->id), m.header.sequence, m.header.log_time_ns,
                          m.header.publish_time_ns, m.data, m.size);
      return true;
    });
    writer.close();
  }
  std::filesystem::rename(partial, p);
  return p.string();
}

}  // namespace tankside::core
