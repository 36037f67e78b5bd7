#pragma once
// SplitMix64 (Steele, Lea & Flood 2014): a seeded generator whose output, and its mapping to
// doubles, is the same on every platform and compiler (std:: distributions are not).

#include <cstdint>

namespace nprt {

struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// [0, 1) from the top 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
};

} // namespace nprt
