#pragma once
// Records a mission: sensor events, the pipeline's outputs and the station's own records
// (parameter changes, bookmarks, link statistics) into MCAP files with protobuf messages.
//
// Each file starts with metadata records (software version, vehicle description, camera
// calibrations, the parameter set in force) and the calibrations (and the tank's outline,
// when known) as messages too, so every
// file of a split mission stands on its own. Log time is the station's receive time; the
// capture time travels in each message. A free-disk-space guard ends the file cleanly, with
// a warning, before the disk fills; after that every record is refused with the reason.
//
// Not thread-safe: one thread at a time uses a recorder (the one that records).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <google/protobuf/message.h>

#include "foxglove/CameraCalibration.pb.h"
#include "tankside/core/log/event_codec.h"
#include "tankside/core/log/mcap_writer.h"
#include "tankside/core/model/sensor_event.h"
#include "tankside/core/model/snapshot.h"

namespace tankside::core::log {

struct MissionMetadata {
  StringMap vehicle;  // free-form description: "name", "cameras", "laser_baseline_m", ...
  std::vector<foxglove::CameraCalibration> calibrations;  // frame_id names the camera
  std::map<std::string, std::string> parameters;          // dotted name -> value text
  // The tank, when the recorder knows it: closed polygons in the world frame (metres), the
  // outer wall first, then each pillar; written on /tank/outline at the start of each file.
  std::vector<std::vector<Eigen::Vector2d>> tank_outline_m;
  std::string tank_name;
};

struct MissionRecorderOptions {
  McapWriterOptions writer;
  ImageEncoding images;
  std::uint64_t split_size_bytes = 0;  // start a new file past this size; 0: never
  std::int64_t split_duration_ns = 0;  // start a new file past this much log time; 0: never
  // Stop cleanly when the disk would have less than this left after the pending chunk.
  std::uint64_t min_free_bytes = 256ull << 20;
  // Free bytes on the file system holding a path; the default asks the system. Tests pass
  // their own to simulate a filling disk.
  std::function<std::uint64_t(const std::string& path)> free_bytes;

  // Throws std::invalid_argument naming the first unusable value.
  void check() const;
};

struct RecordResult {
  bool written = false;
  std::string why;  // when not written
};

class MissionRecorder {
 public:
  // Opens `path` (splits go to <stem>_001<ext>, <stem>_002<ext>, ...). Throws
  // std::runtime_error when it cannot be created, std::invalid_argument for bad options.
  MissionRecorder(const std::string& path, MissionMetadata metadata,
                  MissionRecorderOptions options = {});
  ~MissionRecorder();
  MissionRecorder(const MissionRecorder&) = delete;
  MissionRecorder& operator=(const MissionRecorder&) = delete;

  RecordResult record(const SensorEvent& event);
  // A frame as the vehicle sent it, already JPEG or PNG: stored without re-encoding.
  RecordResult recordCompressedImage(bool forward, const EventHeader& header,
                                     const std::string& format, const void* data,
                                     std::size_t size);
  RecordResult recordParameterChange(Stamp time, const std::string& name,
                                     const std::string& value, const std::string& source);
  RecordResult recordBookmark(Stamp time, const std::string& label, const std::string& note);
  RecordResult recordSnapshot(const Snapshot& snapshot, Stamp receive);
  // Any other message (laser result, VO result, link statistics) on `topic`.
  RecordResult recordMessage(const std::string& topic, const google::protobuf::Message& message,
                             Stamp capture, Stamp receive, std::uint64_t sequence);
  // A message already serialized as `descriptor` says (a frame of the vehicle link): stored
  // byte for byte, without decoding or re-encoding.
  RecordResult recordSerialized(const std::string& topic, const google::protobuf::Descriptor& descriptor,
                                const std::string& data, Stamp capture, Stamp receive,
                                std::uint64_t sequence);

  // Writes the summary of the current file. Further records are refused.
  void close();

  bool stopped() const { return !stop_reason_.empty(); }
  const std::string& stopReason() const { return stop_reason_; }
  const std::vector<std::string>& files() const { return files_; }

 private:
  RecordResult write(const std::string& topic, const google::protobuf::Descriptor& descriptor,
                     const std::string& data, Stamp capture, Stamp receive,
                     std::uint64_t sequence);
  std::uint16_t channelFor(const std::string& topic,
                           const google::protobuf::Descriptor& descriptor);
  void openFile();
  void writeFileStart(std::uint64_t log_time_ns);
  bool diskHasRoom(std::uint64_t next_bytes);
  std::string nextPath() const;

  std::string base_path_;
  MissionMetadata metadata_;
  MissionRecorderOptions options_;
  std::unique_ptr<McapWriter> writer_;
  std::map<std::string, std::uint16_t> channels_;  // topic -> id in the current file
  std::map<std::string, std::uint16_t> schemas_;   // message full name -> id
  std::map<std::string, std::uint64_t> station_sequences_;
  std::vector<std::string> files_;
  bool file_started_ = false;  // calibration messages written
  std::uint64_t file_first_log_ns_ = 0;
  std::uint64_t bytes_since_guard_check_ = 0;
  bool guard_checked_ = false;
  std::string stop_reason_;
};

}  // namespace tankside::core::log
