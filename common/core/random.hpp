// Seeded random numbers with a fully specified algorithm (SplitMix64 seeding
// xoshiro256**), so a seed gives the same sample on every platform and library.
#pragma once

#include <cstdint>

namespace gouge {

class Random {
public:
  explicit Random(std::uint64_t seed);
  std::uint64_t next_u64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

private:
  std::uint64_t s_[4];
};

} // namespace gouge
