#include "noise.hpp"

#include <cmath>
#include <numbers>

namespace walkex::terrain::detail {

double Stream::gaussian() {
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

namespace {

/// A unit gradient for lattice point (i, j): one of 16 directions, chosen by a hash.
void gradient(std::int64_t i, std::int64_t j, std::uint64_t seed, double& gx, double& gy) {
  const std::uint64_t key =
      (static_cast<std::uint64_t>(i) * 0x9E3779B1ull) ^ (static_cast<std::uint64_t>(j) << 32);
  const std::uint64_t h = splitmix64(seed ^ splitmix64(key));
  const double a = static_cast<double>(h & 15u) * (std::numbers::pi / 8.0);
  gx = std::cos(a);
  gy = std::sin(a);
}

double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

}  // namespace

double gradientNoise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  const double tx = x - fx, ty = y - fy;
  double v[4];
  for (int c = 0; c < 4; ++c) {
    const int di = c & 1, dj = c >> 1;
    double gx, gy;
    gradient(i + di, j + dj, seed, gx, gy);
    v[c] = gx * (tx - di) + gy * (ty - dj);
  }
  const double u = fade(tx), w = fade(ty);
  // Scaled so that the range is about [−1, 1] (the raw range is ±√2/2).
  return std::numbers::sqrt2 *
         ((1 - w) * ((1 - u) * v[0] + u * v[1]) + w * ((1 - u) * v[2] + u * v[3]));
}

}  // namespace walkex::terrain::detail
