// A seeded random generator whose output is the same on every platform and standard library.
//
// std::normal_distribution and friends are implementation-defined, so passivearm uses its own:
// xoshiro256** seeded through SplitMix64, uniform doubles from the top 53 bits, and normals by
// the Box-Muller transform (both values used, in order).
#pragma once

#include <cstdint>

namespace passivearm {

class Random {
 public:
  explicit Random(std::uint64_t seed = 1);

  std::uint64_t NextU64();
  // Uniform on [0, 1).
  double Uniform();
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal.
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace passivearm
