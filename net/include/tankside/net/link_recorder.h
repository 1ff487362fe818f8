#pragma once
// Records what a station receives from its vehicle into a mission log while it watches:
// every accepted message of the link, byte for byte (the link's raw tap), on the log's
// topics, as `tankside-cli record` does, plus the station's own bookmarks
// (/station/bookmark), every parameter change made while recording
// (/station/parameter_change, with the set in force in each file's metadata) and the link's
// health once a second (/station/link_statistics, given by the station). The tap is cheap while nothing is recorded; the writing happens on a
// thread of its own, so the link's receiving thread never waits for the disk.
// Thread-safe: tap() from the link's thread, the rest from any one thread.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/log/parameter_change_log.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/model/stamp.h"
#include "tankside/net/wire_message.h"
#include "tankside/operator.pb.h"

namespace tankside::net {

class VehicleLink;

struct RecordingStatus {
  bool recording = false;
  std::vector<std::string> files;
  std::uint64_t bytes = 0;              // on disk, all files of this recording
  double duration_s = 0.0;              // since the recording started
  std::uint64_t messages = 0;           // written
  std::uint64_t bookmarks = 0;
  std::uint64_t parameter_changes = 0;
  std::uint64_t link_statistics = 0;
  std::uint64_t refused = 0;            // not written (the recorder said why: stop_reason)
  std::uint64_t queue_overflows = 0;    // arrived faster than the disk took them: lost
  std::uint64_t free_bytes = 0;         // on the file system of the file
  std::string stop_reason;              // why the recorder stopped by itself (disk full...)
};

class LinkRecorder {
 public:
  explicit LinkRecorder(std::size_t queue_capacity = 20000);
  ~LinkRecorder();  // closes a recording in progress cleanly
  LinkRecorder(const LinkRecorder&) = delete;
  LinkRecorder& operator=(const LinkRecorder&) = delete;

  // The link's raw tap: hands the message to the writer while recording.
  void tap(const WireMessage& message, std::int64_t arrival_ns);

  // Opens `path` with the metadata the link knows (the vehicle's description and
  // calibrations) and, with `parameters`, the parameter set in force; from then on every
  // change of `parameters` is recorded, stamped with the station's clock, until stop().
  // `parameters` must outlive the recording. Throws std::runtime_error when the file cannot
  // be created or a recording runs already.
  void start(const std::string& path, const VehicleLink& link, core::log::MissionRecorderOptions options = {},
             core::ParameterRegistry* parameters = nullptr);
  // Closes the file with its summary; returns the final status.
  RecordingStatus stop();
  // A bookmark at `time` (station clock), stored in the log; false when nothing is recorded.
  bool bookmark(core::Stamp time, const std::string& label, const std::string& note);
  // The link's health over the last interval (link_statistics.h); false when nothing is
  // recorded.
  bool linkStatistics(const tankside::LinkStatistics& statistics);

  bool recording() const { return recording_; }
  RecordingStatus status() const;

 private:
  struct Item {
    bool is_bookmark = false;
    std::optional<tankside::LinkStatistics> statistics;
    WireMessage message;
    std::int64_t arrival_ns = 0;
    core::Stamp bookmark_time;
    std::string label;
    std::string note;
  };
  void run();

  std::size_t capacity_;
  std::atomic<bool> recording_{false};
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Item> queue_;  // guarded by mutex_
  bool stop_thread_ = false;  // guarded by mutex_
  std::unique_ptr<core::log::MissionRecorder> recorder_;
  std::unique_ptr<core::log::ParameterChangeLog> parameter_changes_;  // while recording with parameters
  std::uint64_t statistics_sequence_ = 0;  // the writer's  // used by the writer thread while recording
  std::string path_;
  std::int64_t started_ns_ = 0;
  RecordingStatus counts_;  // guarded by mutex_
  std::thread writer_;
};

}  // namespace tankside::net
