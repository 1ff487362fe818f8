#pragma once
// Runs a per-particle loop in contiguous chunks on a few std::threads, joined before it
// returns. Each chunk touches only its own particles, so results do not depend on the
// thread count; an exception thrown in any chunk is rethrown here after all have joined.

#include <functional>

namespace tankside::core {

// Calls body(begin, end) on disjoint ranges covering [0, count). threads <= 1 runs inline.
void forEachParticleChunk(int count, int threads, const std::function<void(int begin, int end)>& body);

}  // namespace tankside::core
