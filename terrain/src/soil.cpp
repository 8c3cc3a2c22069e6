#include "walkex/terrain/soil.hpp"

#include <cmath>

namespace walkex::terrain {

bool SoilPatch::contains(const Eigen::Vector2d& p) const {
  if (shape == Shape::kEllipse) {
    const double c = std::cos(rotation), s = std::sin(rotation);
    const Eigen::Vector2d d = p - center;
    const double u = (c * d.x() + s * d.y()) / semi_axes.x();
    const double v = (-s * d.x() + c * d.y()) / semi_axes.y();
    return u * u + v * v <= 1.0;
  }
  // Even–odd rule.
  bool inside = false;
  const size_t n = vertices.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = vertices[i];
    const Eigen::Vector2d& b = vertices[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

const SoilParameters& SoilMap::at(double x, double y) const {
  for (auto it = patches.rbegin(); it != patches.rend(); ++it)
    if (it->contains({x, y})) return it->soil;
  return ground;
}

}  // namespace walkex::terrain
