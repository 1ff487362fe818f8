#include "tankside/net/link_statistics.h"

#include <algorithm>
#include <map>
#include <string>

#include "tankside/core/log/event_codec.h"

namespace tankside::net {

tankside::LinkStatistics linkStatisticsBetween(const LinkHealth& previous, const LinkHealth& now,
                                               double interval_s, std::int64_t now_ns) {
  std::map<std::string, const StreamStats*> before;
  for (const StreamStats& s : previous.streams) before[s.topic] = &s;
  std::uint64_t received = 0;
  std::uint64_t lost = 0;
  std::uint64_t bytes = 0;
  double latency_sum_ms = 0.0;
  double latency_max_ms = 0.0;
  int latency_streams = 0;
  for (const StreamStats& s : now.streams) {
    const auto it = before.find(s.topic);
    const StreamStats zero;
    const StreamStats& b = it != before.end() ? *it->second : zero;
    // A counter that went back (the link was opened again) counts from zero.
    const auto delta = [](std::uint64_t a, std::uint64_t was) { return a >= was ? a - was : a; };
    received += delta(s.received, b.received);
    lost += delta(s.gaps, b.gaps);
    bytes += delta(s.bytes, b.bytes);
    if (s.received > 0) {
      latency_sum_ms += s.latency_mean_ms;
      latency_max_ms = std::max(latency_max_ms, s.latency_max_ms);
      ++latency_streams;
    }
  }
  tankside::LinkStatistics out;
  core::log::toTimestamp(core::Stamp::fromNanoseconds(now_ns), *out.mutable_timestamp());
  out.set_interval_s(interval_s);
  out.set_messages_received(received);
  out.set_messages_lost(lost);
  out.set_frames_dropped(now.frames_dropped >= previous.frames_dropped ? now.frames_dropped - previous.frames_dropped
                                                                       : now.frames_dropped);
  out.set_bytes_per_second(interval_s > 0.0 ? static_cast<double>(bytes) / interval_s : 0.0);
  out.set_latency_mean_ms(latency_streams > 0 ? latency_sum_ms / latency_streams : 0.0);
  out.set_latency_max_ms(latency_max_ms);
  out.set_heartbeat_age_ms(now.heartbeat_age_s * 1e3);
  return out;
}

}  // namespace tankside::net
