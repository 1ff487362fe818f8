#pragma once
// Health of one stream of the vehicle link, kept by the station: how many messages came, at
// what rate, how late (capture on the vehicle to arrival at the station, with the clock
// offset taken out), how many the sequence numbers say were lost, how many arrived out of
// order, how many the station dropped (stale frames) and how many were malformed.
// Not thread-safe: the link's receiving thread owns it; snapshots are copies.

#include <cstdint>
#include <deque>
#include <string>

namespace tankside::net {

struct StreamStats {
  std::string topic;
  std::uint64_t received = 0;      // accepted messages
  std::uint64_t bytes = 0;
  std::uint64_t gaps = 0;          // messages missing by their sequence numbers
  std::uint64_t out_of_order = 0;  // older than one already received: dropped
  std::uint64_t dropped = 0;       // replaced in a latest-only mailbox before being taken
  std::uint64_t malformed = 0;     // refused by the decoder
  double rate_hz = 0.0;            // over the last window_s of arrivals
  double latency_last_ms = 0.0;
  double latency_mean_ms = 0.0;    // over the window
  double latency_max_ms = 0.0;     // over the window
  double age_s = -1.0;             // since the last arrival, at the snapshot; -1: never
};

class StreamHealth {
 public:
  explicit StreamHealth(std::string topic, double window_s = 2.0);

  enum class Verdict { kAccepted, kOutOfOrder };
  // `latency_ns`: arrival (station clock) minus capture (vehicle clock) plus the clock offset.
  Verdict onMessage(std::uint64_t sequence, std::int64_t arrival_ns, std::int64_t latency_ns,
                    std::size_t bytes);
  void onMalformed() { ++stats_.malformed; }
  void onDropped() { ++stats_.dropped; }
  // The vehicle restarted: sequences begin again (counts are kept).
  void restartSequence() { last_sequence_valid_ = false; }

  StreamStats snapshot(std::int64_t now_ns) const;

 private:
  StreamStats stats_;
  std::int64_t window_ns_;
  bool last_sequence_valid_ = false;
  std::uint64_t last_sequence_ = 0;
  std::int64_t last_arrival_ns_ = 0;
  struct Arrival {
    std::int64_t at_ns;
    std::int64_t latency_ns;
  };
  std::deque<Arrival> window_;
};

}  // namespace tankside::net
