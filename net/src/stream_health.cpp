#include "tankside/net/stream_health.h"

#include <algorithm>
#include <cmath>

namespace tankside::net {

StreamHealth::StreamHealth(std::string topic, double window_s)
    : window_ns_(static_cast<std::int64_t>(std::llround(std::max(window_s, 0.1) * 1e9))) {
  stats_.topic = std::move(topic);
}

StreamHealth::Verdict StreamHealth::onMessage(std::uint64_t sequence, std::int64_t arrival_ns,
                                              std::int64_t latency_ns, std::size_t bytes) {
  if (last_sequence_valid_) {
    if (sequence <= last_sequence_) {
      ++stats_.out_of_order;
      return Verdict::kOutOfOrder;
    }
    stats_.gaps += sequence - last_sequence_ - 1;
  }
  last_sequence_valid_ = true;
  last_sequence_ = sequence;
  ++stats_.received;
  stats_.bytes += bytes;
  stats_.latency_last_ms = static_cast<double>(latency_ns) * 1e-6;
  last_arrival_ns_ = arrival_ns;
  window_.push_back({arrival_ns, latency_ns});
  while (!window_.empty() && window_.front().at_ns < arrival_ns - window_ns_) window_.pop_front();
  return Verdict::kAccepted;
}

StreamStats StreamHealth::snapshot(std::int64_t now_ns) const {
  StreamStats s = stats_;
  if (stats_.received == 0) return s;
  s.age_s = static_cast<double>(now_ns - last_arrival_ns_) * 1e-9;
  double sum = 0.0;
  double max = -1e300;
  std::size_t n = 0;
  for (const Arrival& a : window_) {
    if (a.at_ns < now_ns - window_ns_) continue;
    sum += static_cast<double>(a.latency_ns);
    max = std::max(max, static_cast<double>(a.latency_ns));
    ++n;
  }
  if (n > 0) {
    s.latency_mean_ms = sum / static_cast<double>(n) * 1e-6;
    s.latency_max_ms = max * 1e-6;
    s.rate_hz = static_cast<double>(n) / (static_cast<double>(window_ns_) * 1e-9);
  }
  return s;
}

}  // namespace tankside::net
