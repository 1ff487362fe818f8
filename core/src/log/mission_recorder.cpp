#include "tankside/core/log/mission_recorder.h"

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "foxglove/CompressedImage.pb.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/log/proto_schema.h"
#include "tankside/core/logging/logger.h"
#include "tankside/core/version.h"
#include "tankside/estimates.pb.h"
#include "tankside/operator.pb.h"
#include "tankside/tank.pb.h"

namespace tankside::core::log {

namespace {

// The guard asks the file system at most once per this many bytes written.
constexpr std::uint64_t kGuardIntervalBytes = 1u << 20;

std::uint64_t systemFreeBytes(const std::string& path) {
  std::error_code error;
  const auto dir = std::filesystem::absolute(path, error).parent_path();
  const std::filesystem::space_info space = std::filesystem::space(dir, error);
  // An unanswerable question must not stop a recording: report plenty.
  return error ? UINT64_MAX : space.available;
}

std::string joined(const google::protobuf::RepeatedField<double>& values) {
  std::ostringstream out;
  out.precision(17);
  for (int i = 0; i < values.size(); ++i) out << (i > 0 ? " " : "") << values.Get(i);
  return out.str();
}

StringMap calibrationMetadata(const foxglove::CameraCalibration& c) {
  return {{"frame_id", c.frame_id()},
          {"width", std::to_string(c.width())},
          {"height", std::to_string(c.height())},
          {"distortion_model", c.distortion_model()},
          {"D", joined(c.d())},
          {"K", joined(c.k())},
          {"R", joined(c.r())},
          {"P", joined(c.p())}};
}

void fill(tankside::Pose2& out, const Pose2& pose) {
  out.set_x_m(pose.x());
  out.set_y_m(pose.y());
  out.set_theta_rad(pose.theta());
}

tankside::SlamEstimate toProto(const Snapshot& s) {
  tankside::SlamEstimate m;
  toTimestamp(s.stamp, *m.mutable_timestamp());
  m.set_step(s.step);
  m.set_filter(s.filter);
  fill(*m.mutable_world_from_body(), s.world_from_body);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.add_pose_covariance(s.pose_covariance(r, c));
  }
  for (const LandmarkEstimate& l : s.landmarks) {
    tankside::LandmarkEstimate* out = m.add_landmarks();
    out->set_id(l.id);
    out->set_x_m(l.position_m.x());
    out->set_y_m(l.position_m.y());
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) out->add_covariance_m2(l.covariance_m2(r, c));
    }
    out->set_sightings(l.sightings);
    out->set_permanent(l.permanent);
  }
  for (const ParticleState& p : s.particles) {
    tankside::Particle* out = m.add_particles();
    fill(*out->mutable_world_from_body(), p.world_from_body);
    out->set_weight(p.weight);
  }
  return m;
}

}  // namespace

void MissionRecorderOptions::check() const {
  writer.check();
  images.check();
  if (split_duration_ns < 0) {
    throw std::invalid_argument("split_duration_ns " + std::to_string(split_duration_ns) +
                                " is negative");
  }
  if (split_size_bytes != 0 && split_size_bytes < writer.chunk_size_bytes) {
    throw std::invalid_argument("split_size_bytes " + std::to_string(split_size_bytes) +
                                " is smaller than one chunk (" +
                                std::to_string(writer.chunk_size_bytes) + ")");
  }
}

MissionRecorder::MissionRecorder(const std::string& path, MissionMetadata metadata,
                                 MissionRecorderOptions options)
    : base_path_(path), metadata_(std::move(metadata)), options_(std::move(options)) {
  options_.check();
  if (!options_.free_bytes) options_.free_bytes = systemFreeBytes;
  if (options_.writer.profile.empty()) options_.writer.profile = kMissionLogProfile;
  openFile();
}

MissionRecorder::~MissionRecorder() = default;  // the writer closes its file

std::string MissionRecorder::nextPath() const {
  if (files_.empty()) return base_path_;
  const std::filesystem::path base(base_path_);
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_%03zu", files_.size());
  return (base.parent_path() / (base.stem().string() + suffix + base.extension().string()))
      .string();
}

void MissionRecorder::openFile() {
  const std::string path = nextPath();
  writer_ = std::make_unique<McapWriter>(path, options_.writer);
  files_.push_back(path);
  channels_.clear();
  schemas_.clear();
  file_started_ = false;
  guard_checked_ = false;

  writer_->writeMetadata({"tankside.software",
                          {{"name", "tankside"},
                           {"version", core::kVersion},
                           {"log_format", kMissionLogProfile},
                           {"file_index", std::to_string(files_.size() - 1)}}});
  writer_->writeMetadata({"tankside.vehicle", metadata_.vehicle});
  for (const foxglove::CameraCalibration& c : metadata_.calibrations) {
    writer_->writeMetadata({"tankside.camera_calibration." + c.frame_id(), calibrationMetadata(c)});
  }
  StringMap parameters(metadata_.parameters.begin(), metadata_.parameters.end());
  writer_->writeMetadata({"tankside.parameters", parameters});
}

void MissionRecorder::writeFileStart(std::uint64_t log_time_ns) {
  file_started_ = true;
  file_first_log_ns_ = log_time_ns;
  for (const foxglove::CameraCalibration& c : metadata_.calibrations) {
    const std::string topic = c.frame_id() == kDownwardCameraFrame ? kDownwardCalibrationTopic
                                                                   : kForwardCalibrationTopic;
    const std::string data = c.SerializeAsString();
    writer_->writeMessage(channelFor(topic, *foxglove::CameraCalibration::descriptor()), 0,
                          log_time_ns, log_time_ns, data.data(), data.size());
  }
  if (!metadata_.tank_outline_m.empty()) {
    tankside::TankOutline outline;
    outline.set_name(metadata_.tank_name);
    for (const auto& polygon : metadata_.tank_outline_m) {
      tankside::TankPolygon* p = outline.add_polygons();
      for (const Eigen::Vector2d& v : polygon) {
        tankside::Pose2* vertex = p->add_vertices();
        vertex->set_x_m(v.x());
        vertex->set_y_m(v.y());
      }
    }
    const std::string data = outline.SerializeAsString();
    writer_->writeMessage(channelFor(kTankOutlineTopic, *tankside::TankOutline::descriptor()), 0, log_time_ns,
                          log_time_ns, data.data(), data.size());
  }
}

std::uint16_t MissionRecorder::channelFor(const std::string& topic,
                                          const google::protobuf::Descriptor& descriptor) {
  const auto found = channels_.find(topic);
  if (found != channels_.end()) return found->second;
  auto schema = schemas_.find(descriptor.full_name());
  if (schema == schemas_.end()) {
    const std::uint16_t id =
        writer_->addSchema(descriptor.full_name(), "protobuf", fileDescriptorSetOf(descriptor));
    schema = schemas_.emplace(descriptor.full_name(), id).first;
  }
  const std::uint16_t id = writer_->addChannel(topic, "protobuf", schema->second);
  channels_[topic] = id;
  return id;
}

bool MissionRecorder::diskHasRoom(std::uint64_t next_bytes) {
  // Counted before compression: an upper bound of what reached the disk since the last look.
  bytes_since_guard_check_ += next_bytes;
  if (guard_checked_ && bytes_since_guard_check_ < kGuardIntervalBytes) return true;
  guard_checked_ = true;
  bytes_since_guard_check_ = 0;
  const std::uint64_t free = options_.free_bytes(writer_->path());
  // Room for the pending chunk, its indexes and the summary must remain above the reserve.
  const std::uint64_t needed = options_.min_free_bytes + options_.writer.chunk_size_bytes + (1u << 20);
  if (free >= needed) return true;
  stop_reason_ = "recording stopped: " + std::to_string(free >> 20) + " MiB free on the disk of " +
                 writer_->path() + ", less than the " + std::to_string(needed >> 20) +
                 " MiB reserve";
  processLogger().warning("log", stop_reason_);
  writer_->close();
  return false;
}

RecordResult MissionRecorder::write(const std::string& topic,
                                    const google::protobuf::Descriptor& descriptor,
                                    const std::string& data, Stamp capture, Stamp receive,
                                    std::uint64_t sequence) {
  if (stopped()) return {false, stop_reason_};
  if (!writer_->isOpen()) return {false, "the recorder is closed"};
  if (receive.nanoseconds() < 0) {
    throw std::invalid_argument(topic + ": receive stamp " + receive.toString() +
                                " s is before the log's epoch");
  }
  const auto log_ns = static_cast<std::uint64_t>(receive.nanoseconds());
  const std::uint64_t publish_ns =
      capture.nanoseconds() >= 0 ? static_cast<std::uint64_t>(capture.nanoseconds()) : log_ns;
  if (file_started_) {
    const bool too_big = options_.split_size_bytes != 0 &&
                         writer_->bytesWritten() + writer_->pendingChunkBytes() >=
                             options_.split_size_bytes;
    const bool too_long = options_.split_duration_ns != 0 && log_ns > file_first_log_ns_ &&
                          log_ns - file_first_log_ns_ >=
                              static_cast<std::uint64_t>(options_.split_duration_ns);
    if (too_big || too_long) {
      writer_->close();
      openFile();
    }
  }
  if (!diskHasRoom(data.size())) return {false, stop_reason_};
  if (!file_started_) writeFileStart(log_ns);
  writer_->writeMessage(channelFor(topic, descriptor), static_cast<std::uint32_t>(sequence),
                        log_ns, publish_ns, data.data(), data.size());
  return {true, {}};
}

RecordResult MissionRecorder::record(const SensorEvent& event) {
  const EncodedEvent encoded = encodeEvent(event, options_.images);
  const EventHeader& header = headerOf(event);
  return write(encoded.topic, *encoded.descriptor, encoded.data, header.capture, header.receive,
               header.sequence);
}

RecordResult MissionRecorder::recordCompressedImage(bool forward, const EventHeader& header,
                                                    const std::string& format, const void* data,
                                                    std::size_t size) {
  foxglove::CompressedImage m;
  toTimestamp(header.capture, *m.mutable_timestamp());
  m.set_frame_id(forward ? kForwardCameraFrame : kDownwardCameraFrame);
  m.set_data(data, size);
  m.set_format(format);
  return write(forward ? kForwardImageTopic : kDownwardImageTopic, *m.GetDescriptor(),
               m.SerializeAsString(), header.capture, header.receive, header.sequence);
}

RecordResult MissionRecorder::recordParameterChange(Stamp time, const std::string& name,
                                                    const std::string& value,
                                                    const std::string& source) {
  tankside::ParameterChange m;
  toTimestamp(time, *m.mutable_timestamp());
  m.set_name(name);
  m.set_value(value);
  m.set_source(source);
  // A later split file must start with the set in force then, this change included.
  metadata_.parameters[name] = value;
  return write(kParameterChangeTopic, *m.GetDescriptor(), m.SerializeAsString(), time, time,
               station_sequences_[kParameterChangeTopic]++);
}

RecordResult MissionRecorder::recordBookmark(Stamp time, const std::string& label,
                                             const std::string& note) {
  tankside::Bookmark m;
  toTimestamp(time, *m.mutable_timestamp());
  m.set_label(label);
  m.set_note(note);
  return write(kBookmarkTopic, *m.GetDescriptor(), m.SerializeAsString(), time, time,
               station_sequences_[kBookmarkTopic]++);
}

RecordResult MissionRecorder::recordSnapshot(const Snapshot& snapshot, Stamp receive) {
  const tankside::SlamEstimate m = toProto(snapshot);
  return write(kSlamEstimateTopic, *m.GetDescriptor(), m.SerializeAsString(), snapshot.stamp,
               receive, snapshot.step);
}

RecordResult MissionRecorder::recordMessage(const std::string& topic,
                                            const google::protobuf::Message& message,
                                            Stamp capture, Stamp receive,
                                            std::uint64_t sequence) {
  return write(topic, *message.GetDescriptor(), message.SerializeAsString(), capture, receive,
               sequence);
}

RecordResult MissionRecorder::recordSerialized(const std::string& topic,
                                               const google::protobuf::Descriptor& descriptor,
                                               const std::string& data, Stamp capture, Stamp receive,
                                               std::uint64_t sequence) {
  return write(topic, descriptor, data, capture, receive, sequence);
}

void MissionRecorder::close() {
  if (writer_ && writer_->isOpen()) writer_->close();
}

}  // namespace tankside::core::log
