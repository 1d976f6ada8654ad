// ringpatch/core/random.hpp — a small, fully specified random number generator (xoshiro256**
// seeded by splitmix64, Blackman & Vigna 2018). We do not use <random> distributions because their
// output is implementation-defined; initial conditions must be identical on every machine.
#pragma once

#include <cstdint>

namespace ringpatch {

class Random {
 public:
  explicit Random(std::uint64_t seed);

  std::uint64_t next();
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

 private:
  std::uint64_t state_[4];
};

}  // namespace ringpatch
