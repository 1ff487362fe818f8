#include "tankside/net/link_recorder.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <google/protobuf/descriptor.h>

#include "tankside/core/log/event_codec.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/logging/logger.h"
#include "tankside/net/link_protocol.h"
#include "tankside/net/vehicle_link.h"

namespace tankside::net {

namespace fs = std::filesystem;

LinkRecorder::LinkRecorder(std::size_t queue_capacity) : capacity_(queue_capacity == 0 ? 1 : queue_capacity) {}

LinkRecorder::~LinkRecorder() {
  if (writer_.joinable()) stop();
}

void LinkRecorder::tap(const WireMessage& message, std::int64_t arrival_ns) {
  if (!recording_ || message.topic == kHeartbeatTopic) return;
  {
    std::lock_guard lock(mutex_);
    if (!recording_) return;
    if (queue_.size() >= capacity_) {
      ++counts_.queue_overflows;
      return;
    }
    Item item;
    item.message = message;
    item.arrival_ns = arrival_ns;
    queue_.push_back(std::move(item));
  }
  wake_.notify_one();
}

void LinkRecorder::start(const std::string& path, const VehicleLink& link, core::log::MissionRecorderOptions options,
                         core::ParameterRegistry* parameters) {
  if (writer_.joinable()) throw std::runtime_error("a recording runs already (" + path_ + ")");
  core::log::MissionMetadata metadata;
  const LinkHealth h = link.health();
  metadata.vehicle["endpoint"] = h.endpoint;
  metadata.vehicle["recorded_by"] = link.stationName();
  if (const auto d = link.description()) {
    metadata.vehicle["name"] = d->name();
    metadata.vehicle["kind"] = d->kind();
    metadata.vehicle["command_timeout_s"] = std::to_string(d->command_timeout_s());
    for (const auto& [k, v] : d->properties()) metadata.vehicle[k] = v;
  } else {
    metadata.vehicle["name"] = h.vehicle_name.empty() ? std::string("unknown vehicle") : h.vehicle_name;
  }
  for (const bool forward : {true, false}) {
    if (const auto c = link.calibration(forward)) metadata.calibrations.push_back(*c);
  }
  if (parameters != nullptr) {
    for (const auto& [name, value] : parameters->values()) metadata.parameters[name] = core::formatParameterValue(value);
  }
  // Throws when the file cannot be created: nothing has changed then.
  auto recorder = std::make_unique<core::log::MissionRecorder>(path, std::move(metadata), std::move(options));
  {
    std::lock_guard lock(mutex_);
    queue_.clear();
    counts_ = {};
    counts_.recording = true;
    counts_.files = recorder->files();
    stop_thread_ = false;
  }
  recorder_ = std::move(recorder);
  statistics_sequence_ = 0;
  if (parameters != nullptr) {
    parameter_changes_ = std::make_unique<core::log::ParameterChangeLog>(
        *parameters, "station", [] { return core::Stamp::fromNanoseconds(VehicleLink::nowNs()); });
  }
  path_ = path;
  started_ns_ = VehicleLink::nowNs();
  recording_ = true;
  writer_ = std::thread([this] { run(); });
  core::processLogger().info("record", "recording " + h.endpoint + " to " + path);
}

bool LinkRecorder::bookmark(core::Stamp time, const std::string& label, const std::string& note) {
  {
    std::lock_guard lock(mutex_);
    if (!recording_) return false;
    Item item;
    item.is_bookmark = true;
    item.bookmark_time = time;
    item.label = label;
    item.note = note;
    queue_.push_back(std::move(item));  // never refused for a full queue: the pilot asked for it
  }
  wake_.notify_one();
  return true;
}

void LinkRecorder::run() {
  while (true) {
    std::deque<Item> batch;
    bool last = false;
    {
      std::unique_lock lock(mutex_);
      // Woken by every message; a parameter change made while no message arrives is written
      // within the wait.
      wake_.wait_for(lock, std::chrono::milliseconds(250), [this] { return stop_thread_ || !queue_.empty(); });
      batch.swap(queue_);
      last = batch.empty() && stop_thread_;
    }
    std::uint64_t written = 0, refused = 0, bookmarks = 0, statistics = 0, changes = 0;
    std::string why;
    if (parameter_changes_) {
      const std::size_t refused_before = parameter_changes_->refused();
      changes = parameter_changes_->writeTo(*recorder_);
      refused += parameter_changes_->refused() - refused_before;
      written += changes;
    }
    for (Item& item : batch) {
      core::log::RecordResult r;
      if (item.is_bookmark) {
        r = recorder_->recordBookmark(item.bookmark_time, item.label, item.note);
        if (r.written) ++bookmarks;
      } else if (item.statistics) {
        const core::Stamp stamp = core::log::fromTimestamp(item.statistics->timestamp());
        r = recorder_->recordMessage(core::log::kLinkStatisticsTopic, *item.statistics, stamp, stamp,
                                     statistics_sequence_++);
        if (r.written) ++statistics;
      } else {
        const google::protobuf::Descriptor* descriptor =
            google::protobuf::DescriptorPool::generated_pool()->FindMessageTypeByName(item.message.schema);
        if (descriptor == nullptr) {
          r.why = "unknown schema '" + item.message.schema + "'";  // the link checked it: cannot happen
        } else {
          r = recorder_->recordSerialized(item.message.topic, *descriptor, item.message.payload,
                                          core::Stamp::fromNanoseconds(item.message.capture_ns),
                                          core::Stamp::fromNanoseconds(item.arrival_ns), item.message.sequence);
        }
      }
      if (r.written) {
        ++written;
      } else {
        ++refused;
        why = r.why;
      }
    }
    std::lock_guard lock(mutex_);
    counts_.messages += written;
    counts_.refused += refused;
    counts_.bookmarks += bookmarks;
    counts_.link_statistics += statistics;
    counts_.parameter_changes += changes;
    counts_.files = recorder_->files();
    if (recorder_->stopped()) counts_.stop_reason = recorder_->stopReason();
    if (!why.empty() && counts_.stop_reason.empty()) counts_.stop_reason = why;
    if (last) break;
  }
}

bool LinkRecorder::linkStatistics(const tankside::LinkStatistics& statistics) {
  {
    std::lock_guard lock(mutex_);
    if (!recording_) return false;
    Item item;
    item.statistics = statistics;
    queue_.push_back(std::move(item));
  }
  wake_.notify_one();
  return true;
}

RecordingStatus LinkRecorder::stop() {
  if (!writer_.joinable()) return status();
  recording_ = false;
  {
    std::lock_guard lock(mutex_);
    stop_thread_ = true;
  }
  wake_.notify_one();
  writer_.join();
  parameter_changes_.reset();  // every change up to the writer's last round is in the file
  recorder_->close();
  {
    std::lock_guard lock(mutex_);
    counts_.recording = false;
    counts_.files = recorder_->files();
    counts_.duration_s = static_cast<double>(VehicleLink::nowNs() - started_ns_) * 1e-9;
  }
  recorder_.reset();
  const RecordingStatus final_status = status();
  core::processLogger().info("record", "recording closed: " + path_ + " (" + std::to_string(final_status.messages) +
                                           " messages, " + std::to_string(final_status.bookmarks) + " bookmarks)");
  return final_status;
}

RecordingStatus LinkRecorder::status() const {
  RecordingStatus s;
  {
    std::lock_guard lock(mutex_);
    s = counts_;
  }
  s.recording = recording_;
  if (s.recording) s.duration_s = static_cast<double>(VehicleLink::nowNs() - started_ns_) * 1e-9;
  std::error_code ec;
  for (const std::string& f : s.files) {
    const auto size = fs::file_size(f, ec);
    if (!ec) s.bytes += size;
  }
  if (!s.files.empty()) {
    fs::path dir = fs::absolute(fs::path(s.files.back()), ec).parent_path();
    const fs::space_info space = fs::space(dir, ec);
    if (!ec) s.free_bytes = space.available;
  }
  return s;
}

}  // namespace tankside::net
