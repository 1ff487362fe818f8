#include "tankside/core/slam/particle_loop.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace tankside::core {

namespace {

// Below this many particles per thread, starting a thread costs more than it saves.
constexpr int kMinParticlesPerThread = 64;

}  // namespace

void forEachParticleChunk(int count, int threads, const std::function<void(int begin, int end)>& body) {
  if (count <= 0) return;
  const int chunks = std::clamp(std::min(threads, count / kMinParticlesPerThread), 1, count);
  if (chunks == 1) {
    body(0, count);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(chunks));
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(chunks - 1));
  const auto run = [&](int chunk) {
    const int begin = static_cast<int>(static_cast<long long>(count) * chunk / chunks);
    const int end = static_cast<int>(static_cast<long long>(count) * (chunk + 1) / chunks);
    try {
      body(begin, end);
    } catch (...) {
      errors[static_cast<std::size_t>(chunk)] = std::current_exception();  // rethrown below
    }
  };
  for (int chunk = 1; chunk < chunks; ++chunk) workers.emplace_back(run, chunk);
  run(0);
  for (std::thread& worker : workers) worker.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace tankside::core
