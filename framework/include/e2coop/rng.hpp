#pragma once
// Seeded randomness with a fixed, documented algorithm so that the same seed gives the same flight,
// bit for bit, on every standard library (std::uniform_real_distribution is implementation-defined).

#include <cstdint>

namespace e2coop {

/// SplitMix64 for seeding, xoshiro256** for the stream (Blackman & Vigna).
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed);
  std::uint64_t next();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller, one value per call; deterministic).
  double normal();

  /// Derives an independent stream for a sub-task (a member, a run) from this seed.
  static std::uint64_t derive(std::uint64_t seed, std::uint64_t stream);

 private:
  std::uint64_t s_[4] = {0, 0, 0, 0};
};

}  // namespace e2coop
