// The Tankside side of the MCAP conformance test (see run_conformance.sh):
//   conformance_tool write DIR   writes mission logs with every compression kind and
//                                DIR/expected.json describing what an MCAP reader must find
//   conformance_tool read FILE   checks a log written by @mcap/core; exit 1 with the reason
//                                on a mismatch
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "tankside/core/log/event_codec.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/log/mission_topics.h"

namespace {

using namespace tankside::core;
using namespace tankside::core::log;

EventHeader at(double capture_s, std::uint64_t sequence) {
  EventHeader h;
  h.capture = Stamp::fromSeconds(capture_s);
  h.receive = Stamp::fromSeconds(capture_s + 0.015);
  h.sequence = sequence;
  return h;
}

std::string ns(Stamp s) { return std::to_string(s.nanoseconds()); }

// One mission, the same in every file; expectations are written from the same numbers.
nlohmann::json writeMission(const std::string& path, McapCompression compression) {
  MissionRecorderOptions options;
  options.writer.compression = compression;
  options.writer.chunk_size_bytes = 8 * 1024;  // several chunks
  MissionMetadata metadata;
  metadata.vehicle = {{"name", "conformance vehicle"}};
  metadata.parameters = {{"laser.threshold", "40"}};
  foxglove::CameraCalibration calibration;
  calibration.set_frame_id(kForwardCameraFrame);
  calibration.set_width(64);
  calibration.set_height(48);
  metadata.calibrations.push_back(calibration);
  MissionRecorder recorder(path, metadata, options);

  nlohmann::json headings = nlohmann::json::array();
  nlohmann::json images = nlohmann::json::array();
  std::map<std::string, int> counts;
  cv::Mat image(48, 64, CV_8UC3, cv::Scalar(20, 180, 20));
  for (int i = 0; i < 60; ++i) {
    const double t = 10.0 + 0.1 * i;
    const HeadingMeasurement heading{at(t, static_cast<std::uint64_t>(i)), -1.5 + 0.05 * i, 0.02};
    recorder.record(heading);
    headings.push_back({{"log_time", ns(heading.header.receive)},
                        {"capture_ns", ns(heading.header.capture)},
                        {"sequence", i},
                        {"heading_rad", heading.heading_rad},
                        {"sigma_rad", heading.sigma_rad}});
    ++counts[kHeadingTopic];
    if (i % 6 == 0) {
      cv::circle(image, {i % 64, 24}, 5, cv::Scalar(255, 255, 255), cv::FILLED);
      const ForwardFrame frame{at(t + 0.03, static_cast<std::uint64_t>(i / 6)), image.clone()};
      recorder.record(frame);
      images.push_back({{"log_time", ns(frame.header.receive)},
                        {"capture_ns", ns(frame.header.capture)}});
      ++counts[kForwardImageTopic];
    }
  }
  recorder.record(PilotCommand{at(20.0, 0), 0.5, -0.25, 0.125});
  ++counts[kPilotCommandTopic];
  recorder.recordParameterChange(Stamp::fromSeconds(20.5), "laser.threshold", "55", "panel");
  ++counts[kParameterChangeTopic];
  recorder.recordBookmark(Stamp::fromSeconds(21.0), "end", "conformance");
  ++counts[kBookmarkTopic];
  counts[kForwardCalibrationTopic] = 1;
  recorder.close();

  int total = 0;
  for (const auto& [topic, n] : counts) total += n;
  return {{"file", path},
          {"compression", compressionName(compression)},
          {"messages", total},
          {"counts", counts},
          {"headings", headings},
          {"images", images},
          {"pilot", {{"surge", 0.5}, {"sway", -0.25}, {"yaw_rate", 0.125}}},
          {"parameter_change", {{"name", "laser.threshold"}, {"value", "55"}}},
          {"metadata", {"tankside.software", "tankside.vehicle",
                        "tankside.camera_calibration.forward_camera", "tankside.parameters"}}};
}

int write(const std::string& dir) {
  nlohmann::json files = nlohmann::json::array();
  files.push_back(writeMission(dir + "/tankside_zstd.mcap", McapCompression::kZstd));
  files.push_back(writeMission(dir + "/tankside_lz4.mcap", McapCompression::kLz4));
  files.push_back(writeMission(dir + "/tankside_none.mcap", McapCompression::kNone));
  std::ofstream(dir + "/expected.json") << nlohmann::json{{"files", files}}.dump(1) << "\n";
  return 0;
}

// What the JavaScript side writes (conformance.mjs, writeLog): 10 headings and 3 JSON notes.
int read(const std::string& path) {
  const McapReader reader = McapReader::open(path);
  auto fail = [&](const std::string& why) {
    std::cerr << path << ": " << why << "\n";
    return 1;
  };
  if (!reader.problems().empty()) return fail(reader.problems().front().toString());
  if (reader.statistics().message_count != 13) {
    return fail("expected 13 messages, the statistics say " +
                std::to_string(reader.statistics().message_count));
  }
  int headings = 0;
  int notes = 0;
  std::string why;
  std::uint64_t previous = 0;
  const McapReadReport report = reader.readMessages({}, [&](const McapMessageView& m) {
    if (m.header.log_time_ns < previous) why = "log times go backwards";
    previous = m.header.log_time_ns;
    const McapSchema* schema = reader.schemaOf(*m.channel);
    if (m.channel->topic == kHeadingTopic) {
      const DecodedEvent d = decodeEvent(schema ? schema->name : "", m.channel->topic, m.data,
                                         m.size, m.header.log_time_ns, m.header.sequence);
      const auto* h = d.event ? std::get_if<HeadingMeasurement>(&*d.event) : nullptr;
      if (h == nullptr) {
        why = "heading does not decode: " + d.why;
        return false;
      }
      const int i = headings++;
      const std::int64_t capture_ns = (100 + i) * 1'000'000'000ll + 500'000'000;
      if (h->heading_rad != i * 0.25 - 1.0 || h->header.capture.nanoseconds() != capture_ns ||
          m.header.log_time_ns != static_cast<std::uint64_t>(capture_ns + 100'000'000) ||
          m.header.sequence != static_cast<std::uint32_t>(i)) {
        why = "heading " + std::to_string(i) + " differs";
        return false;
      }
    } else if (m.channel->topic == "/js/note") {
      const std::string text(reinterpret_cast<const char*>(m.data), m.size);
      if (m.channel->message_encoding != "json" ||
          text.find("\"n\":" + std::to_string(notes)) == std::string::npos) {
        why = "note " + std::to_string(notes) + " differs: " + text;
        return false;
      }
      ++notes;
    }
    return true;
  });
  if (!why.empty()) return fail(why);
  if (!report.problems.empty()) return fail(report.problems.front().toString());
  if (headings != 10 || notes != 3) {
    return fail("read " + std::to_string(headings) + " headings and " + std::to_string(notes) +
                " notes, expected 10 and 3");
  }
  const auto metadata = reader.readMetadata();
  if (metadata.size() != 1 || metadata[0].name != "js" ||
      metadata[0].metadata.count("writer") == 0) {
    return fail("the metadata record 'js' is missing");
  }
  std::cout << path << ": " << headings + notes << " messages read and checked ("
            << (reader.hasSummary() ? "summary" : "scan") << ")\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc == 3 ? argv[1] : "";
  try {
    if (mode == "write") return write(argv[2]);
    if (mode == "read") return read(argv[2]);
  } catch (const std::exception& e) {
    std::cerr << "conformance_tool: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "usage: conformance_tool write DIR | read FILE\n";
  return 2;
}
