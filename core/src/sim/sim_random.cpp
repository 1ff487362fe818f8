#include "tankside/core/sim/sim_random.h"

#include <cmath>

namespace tankside::core {

namespace {

std::uint64_t splitMix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  return splitMix(splitMix(seed) ^ (stream * 0xd1b54a32d192ed03ULL));
}

double latticeUniform(std::uint64_t seed, std::int64_t i, std::int64_t j) {
  const std::uint64_t h = splitMix(seed ^ splitMix(static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ULL +
                                                   static_cast<std::uint64_t>(j)));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

double SimRandom::uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

std::uint64_t SimRandom::below(std::uint64_t n) {
  // Rejection keeps the result exactly uniform.
  const std::uint64_t limit = ~0ULL - (~0ULL % n);
  std::uint64_t value = engine_();
  while (value >= limit) value = engine_();
  return value % n;
}

double SimRandom::gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

}  // namespace tankside::core
