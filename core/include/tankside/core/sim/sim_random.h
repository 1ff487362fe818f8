#pragma once
// Deterministic random numbers for the simulator.
//
// The engine is std::mt19937_64, whose sequence the C++ standard fixes; the distributions are
// our own, because std::normal_distribution and friends may differ between standard
// libraries, and "same seed, same bytes" must hold wherever the simulator is built.

#include <cstdint>
#include <random>

namespace tankside::core {

// A well-mixed 64-bit value of (seed, stream): gives every simulated component its own
// independent seed, so switching one sensor off does not change another's noise.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

// Stateless hash of a lattice point, for procedural textures: uniform in [0, 1).
double latticeUniform(std::uint64_t seed, std::int64_t i, std::int64_t j);

class SimRandom {
 public:
  explicit SimRandom(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1) with 53 random bits.
  double uniform();
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  // Uniform integer in [0, n) for n > 0.
  std::uint64_t below(std::uint64_t n);
  // Standard normal (Marsaglia polar method).
  double gaussian();
  double gaussian(double mean, double sigma) { return mean + sigma * gaussian(); }
  bool bernoulli(double p) { return uniform() < p; }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace tankside::core
