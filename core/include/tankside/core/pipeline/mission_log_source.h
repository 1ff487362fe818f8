#pragma once
// A recorded mission played back as an EventSource (event_source.h): a .mcap mission log or
// a .rblog text log.
//
// Opening is instant for a mission log: only its summary, the forward camera's calibration
// and its first truth pose are read. Events are then read a few chunks at a time, in
// log-time order (the capture time), and a seek goes through the log's chunk index to the
// first chunk that holds the wanted time.
//
// Played paced (the station), each event is handed out when its capture time comes on the
// wall clock at the chosen rate (0.1x to 10x). It never drops: when the consumer is slower,
// the next event is handed out late and the clock restarts from it (the replay runs slower
// and says so in SourceStatus::lagging), so the events, and the numbers computed from
// them, are the same at any rate. Unpaced (`tankside-cli`), events come as fast as they are
// pulled. Damaged records are skipped, each named once in SourceStatus::problems.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/pipeline/event_source.h"

namespace tankside::core {

struct MissionLogSourceOptions {
  bool paced = true;
  double rate = 1.0;
  bool start_paused = false;
  // Channels to read (mission logs only); empty: every channel.
  std::vector<std::string> topics;
  // Events read ahead at a time: at least this much log time, up to the next chunk's end.
  double read_ahead_s = 0.2;
};

class MissionLogSource : public EventSource {
 public:
  static constexpr double kMinRate = 0.1;
  static constexpr double kMaxRate = 10.0;

  // Throws std::runtime_error naming the file and why it cannot be played (missing, not a
  // .mcap or .rblog, not an MCAP file, an unreadable text log).
  static std::unique_ptr<MissionLogSource> open(const std::string& path, MissionLogSourceOptions options = {});
  ~MissionLogSource() override;

  SourceDescription describe() const override { return description_; }
  SourceItem next(std::chrono::milliseconds timeout) override;
  SourceStatus status() const override;
  void interrupt() override;

  void setPaused(bool paused) override;
  // Clamped to [kMinRate, kMaxRate].
  void setRate(double rate) override;
  void seek(Stamp to) override;
  void stepOnce() override;
  void fastForwardTo(Stamp until) override;
  void cancelFastForward() override;

  bool isMissionLog() const { return mcap_ != nullptr; }
  const log::McapReader* reader() const { return mcap_.get(); }
  // What the reader found wrong in the file's structure (a missing summary, a cut-short
  // end), apart from the problems met while reading events (status().problems, which
  // begin with an unreadable calibration).
  const std::vector<std::string>& indexProblems() const { return index_problems_; }

 private:
  MissionLogSource() = default;
  // Reads the next stretch of events into buffer_; false at the end of the log.
  bool refill();
  void addProblem(const std::string& problem);

  std::string path_;
  MissionLogSourceOptions options_;
  SourceDescription description_;
  std::vector<std::string> opening_problems_;
  std::vector<std::string> index_problems_;
  std::unique_ptr<log::McapReader> mcap_;
  std::vector<std::uint64_t> chunk_ends_ns_;  // sorted, unique
  std::vector<SensorEvent> text_events_;      // a text log, read whole

  // The consumer's side: only next() touches these.
  std::deque<SensorEvent> buffer_;
  std::uint64_t cursor_ns_ = 0;   // mission log: the next log time to read from
  bool read_all_ = false;         // mission log: nothing after cursor_ns_
  std::size_t text_next_ = 0;     // text log: the next event
  std::chrono::steady_clock::time_point anchor_wall_{};
  std::optional<Stamp> anchor_stamp_;

  // Controls, from any thread.
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool paused_ = false;
  double rate_ = 1.0;
  std::optional<Stamp> pending_seek_;
  std::optional<Stamp> fast_forward_until_;
  int steps_ = 0;
  bool interrupted_ = false;
  bool controls_changed_ = false;  // re-anchor the clock at the next event
  std::chrono::steady_clock::time_point lagging_until_{};
  SourceStatus status_;
  std::vector<std::string> seen_problems_;
};

}  // namespace tankside::core
