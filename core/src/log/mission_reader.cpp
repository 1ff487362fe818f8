#include "tankside/core/log/mission_reader.h"

#include <set>

#include "tankside/core/log/event_codec.h"

namespace tankside::core::log {

namespace {

bool isSensorSchema(const std::string& name) {
  static const std::set<std::string> kNames = {
      "foxglove.CompressedImage",   "tankside.Heading",           "tankside.VelocityOdometry",
      "tankside.PoseDeltaOdometry", "tankside.TranslationOdometry", "tankside.LandmarkSightings",
      "tankside.RangeScan",         "tankside.PilotCommand",      "tankside.GroundTruthPose",
      "tankside.GroundTruthLandmark"};
  return kNames.count(name) > 0;
}

}  // namespace

MissionReadReport readSensorEvents(const McapReader& reader, const McapReadOptions& options,
                                   const std::function<bool(SensorEvent&&)>& on_event) {
  MissionReadReport report;
  const McapReadReport read = reader.readMessages(options, [&](const McapMessageView& m) {
    const McapSchema* schema = reader.schemaOf(*m.channel);
    if (schema == nullptr || schema->encoding != "protobuf" || !isSensorSchema(schema->name)) {
      ++report.other_messages;
      return true;
    }
    DecodedEvent decoded = decodeEvent(schema->name, m.channel->topic, m.data, m.size,
                                       m.header.log_time_ns, m.header.sequence);
    if (!decoded.event) {
      ++report.undecodable;
      report.problems.push_back({m.source_offset, m.channel->topic + " at log time " +
                                                      std::to_string(m.header.log_time_ns) +
                                                      " ns: " + decoded.why + "; skipped"});
      return true;
    }
    ++report.events;
    if (!on_event(std::move(*decoded.event))) {
      report.stopped = true;
      return false;
    }
    return true;
  });
  report.problems.insert(report.problems.begin(), read.problems.begin(), read.problems.end());
  return report;
}

}  // namespace tankside::core::log
