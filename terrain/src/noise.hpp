// Seeded, portable randomness for terrain: splitmix64 for draws, hashed-gradient (Perlin-style)
// noise for surfaces. No std distributions: their output is implementation-defined, and the same
// spec and seed must give the same terrain with any standard library.
#pragma once

#include <cstdint>

namespace walkex::terrain::detail {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A reproducible stream of uniform numbers.
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : state_(splitmix64(seed)) {}
  double uniform() {  // [0, 1) with 53 random bits
    state_ = splitmix64(state_);
    return static_cast<double>(state_ >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double gaussian();  // Box–Muller

 private:
  std::uint64_t state_;
};

/// 2-D gradient noise in about [−1, 1], zero at integer lattice points.
double gradientNoise(double x, double y, std::uint64_t seed);

}  // namespace walkex::terrain::detail
