#pragma once
// ZeroMQ's authentication protocol (ZAP, RFC 27) for the vehicle: a thread answering
// inproc://zeromq.zap.01 that lets in CURVE clients whose public key is on the allow-list and
// refuses everyone else. Private to net/.

#include <atomic>
#include <cstdint>
#include <set>
#include <string>
#include <thread>

#include <zmq.hpp>

namespace tankside::net {

class ZapHandler {
 public:
  // Binds the ZAP endpoint in `context` (before any CURVE server socket binds).
  ZapHandler(zmq::context_t& context, std::set<std::string> allowed_z85);
  ~ZapHandler();
  ZapHandler(const ZapHandler&) = delete;
  ZapHandler& operator=(const ZapHandler&) = delete;

  std::uint64_t allowed() const { return allowed_count_; }
  std::uint64_t refused() const { return refused_count_; }

 private:
  void run();

  zmq::socket_t socket_;
  std::set<std::string> allowed_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> allowed_count_{0};
  std::atomic<std::uint64_t> refused_count_{0};
  std::thread thread_;
};

}  // namespace tankside::net
