#include "features.hpp"

#include <cmath>
#include <numbers>

namespace walkex::terrain::detail {

double featureHeight(const Feature& f, double x, double y) {
  const double dx = x - f.position.x(), dy = y - f.position.y();
  switch (f.kind) {
    case Feature::Kind::kGaussianBump: {
      const double r2 = dx * dx + dy * dy, s2 = f.size * f.size;
      return r2 > 36.0 * s2 ? 0.0 : f.height * std::exp(-0.5 * r2 / s2);  // beyond 6σ: < 1.6e-8·h
    }
    case Feature::Kind::kFlatTopBump: {
      // Well outside its flank: 0 without the hypot (most of a terrain's cells); the margin keeps
      // every cell near the flank's end on the exact path below.
      const double reach = f.size + f.edge, r2 = dx * dx + dy * dy;
      if (r2 > reach * reach * (1.0 + 1e-9)) return 0.0;
      const double r = std::hypot(dx, dy);
      if (r <= f.size) return f.height;
      if (r >= f.size + f.edge) return 0.0;
      return f.height * 0.5 * (1.0 + std::cos(std::numbers::pi * (r - f.size) / f.edge));
    }
    case Feature::Kind::kStepEdge: {
      // Signed distance along the uphill direction; a sine ramp `size` wide.
      const double s = dx * std::cos(f.direction) + dy * std::sin(f.direction);
      if (s <= -0.5 * f.size) return 0.0;
      if (s >= 0.5 * f.size) return f.height;
      return f.height * (0.5 + 0.5 * std::sin(std::numbers::pi * s / f.size));
    }
    case Feature::Kind::kRock: {
      // A spherical cap of base radius R = size and height |h|.
      const double h = std::abs(f.height), R = f.size, r2 = dx * dx + dy * dy;
      if (h == 0.0 || r2 >= R * R) return 0.0;
      const double rho = (R * R + h * h) / (2.0 * h);
      const double z = std::sqrt(rho * rho - r2) - (rho - h);
      return std::copysign(z, f.height);
    }
  }
  return 0.0;
}

}  // namespace walkex::terrain::detail
