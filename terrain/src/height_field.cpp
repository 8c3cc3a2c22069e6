#include "walkex/terrain/height_field.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "walkex/common/check.hpp"

namespace walkex::terrain {

HeightField::HeightField(double x0, double y0, double resolution, int nx, int ny)
    : x0_(x0),
      y0_(y0),
      res_(resolution),
      nx_(nx),
      ny_(ny),
      h_(static_cast<size_t>(nx) * static_cast<size_t>(ny), 0.0) {
  WALKEX_THROW_UNLESS(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(resolution) &&
                          resolution > 0.0 && nx >= 2 && ny >= 2,
                      "needs a finite origin, resolution > 0 and at least 2×2 vertices, got (" +
                          std::to_string(x0) + ", " + std::to_string(y0) + "), " +
                          std::to_string(resolution) + " m, " + std::to_string(nx) + "×" +
                          std::to_string(ny));
}

double HeightField::minHeight() const { return *std::min_element(h_.begin(), h_.end()); }
double HeightField::maxHeight() const { return *std::max_element(h_.begin(), h_.end()); }

bool HeightField::contains(double x, double y) const {
  return x >= x0_ && y >= y0_ && x <= xMax() && y <= yMax();
}

void HeightField::requireInside(double x, double y) const {
  if (contains(x, y)) return;
  std::ostringstream os;
  os << "height field query at (" << x << ", " << y << ") outside [" << x0_ << ", " << xMax()
     << "] × [" << y0_ << ", " << yMax() << "]";
  throw std::out_of_range(os.str());
}

void HeightField::locate(double x, double y, int& i, int& j, double& tx, double& ty) const {
  const double fx = (x - x0_) / res_, fy = (y - y0_) / res_;
  i = std::min(static_cast<int>(fx), nx_ - 2);  // the last vertex belongs to the last cell
  j = std::min(static_cast<int>(fy), ny_ - 2);
  tx = fx - i;
  ty = fy - j;
}

double HeightField::height(double x, double y) const {
  requireInside(x, y);
  int i, j;
  double tx, ty;
  locate(x, y, i, j, tx, ty);
  const double h00 = at(i, j), h10 = at(i + 1, j), h01 = at(i, j + 1), h11 = at(i + 1, j + 1);
  return (1 - ty) * ((1 - tx) * h00 + tx * h10) + ty * ((1 - tx) * h01 + tx * h11);
}

std::optional<double> HeightField::tryHeight(double x, double y) const {
  if (!contains(x, y)) return std::nullopt;
  return height(x, y);
}

Eigen::Vector3d HeightField::normal(double x, double y) const {
  requireInside(x, y);
  int i, j;
  double tx, ty;
  locate(x, y, i, j, tx, ty);
  const double h00 = at(i, j), h10 = at(i + 1, j), h01 = at(i, j + 1), h11 = at(i + 1, j + 1);
  // Gradient of the bilinear patch at (tx, ty).
  const double dhdx = ((1 - ty) * (h10 - h00) + ty * (h11 - h01)) / res_;
  const double dhdy = ((1 - tx) * (h01 - h00) + tx * (h11 - h10)) / res_;
  return Eigen::Vector3d(-dhdx, -dhdy, 1.0).normalized();
}

double HeightField::twist(double x, double y) const {
  requireInside(x, y);
  int i, j;
  double tx, ty;
  locate(x, y, i, j, tx, ty);
  return (at(i + 1, j + 1) - at(i + 1, j) - at(i, j + 1) + at(i, j)) / (res_ * res_);
}

}  // namespace walkex::terrain
