#include "features.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace walkex::terrain::detail {

namespace {

/// 0 below −width/2, 1 above width/2, a half sine between.
double sineRamp(double s, double width) {
  if (s <= -0.5 * width) return 0.0;
  if (s >= 0.5 * width) return 1.0;
  return 0.5 + 0.5 * std::sin(std::numbers::pi * s / width);
}

}  // namespace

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
      // Signed distance along the uphill direction; a sine ramp `size` wide. Of finite length,
      // the plateau ends along the edge with the same ramp.
      const double c = std::cos(f.direction), sn = std::sin(f.direction);
      const double s = dx * c + dy * sn;
      double h = sineRamp(s, f.size) * f.height;
      if (f.length > 0.0 && h != 0.0) {
        const double along = -dx * sn + dy * c;
        h *= sineRamp(0.5 * f.length - std::abs(along), f.size);
      }
      return h;
    }
    case Feature::Kind::kBox:
    case Feature::Kind::kTrench: {
      // A rectangle `length` × `width` turned by `direction`: its top (a trench's floor) flat,
      // its sides vertical or running out linearly over `ramp`.
      const double c = std::cos(f.direction), sn = std::sin(f.direction);
      const double u = std::abs(dx * c + dy * sn) - 0.5 * f.length;
      const double v = std::abs(-dx * sn + dy * c) - 0.5 * f.width;
      const double h = f.kind == Feature::Kind::kTrench ? -f.height : f.height;
      if (u <= 0.0 && v <= 0.0) return h;
      if (f.ramp <= 0.0) return 0.0;
      const double out = std::hypot(std::max(u, 0.0), std::max(v, 0.0));
      return out >= f.ramp ? 0.0 : h * (1.0 - out / f.ramp);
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
