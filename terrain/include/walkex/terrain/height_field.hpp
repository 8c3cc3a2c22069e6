// A regular grid of heights over the x–y plane of the inertial frame I, with bilinear height
// and surface normal between the vertices. Copyable value.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace walkex::terrain {

class HeightField {
 public:
  HeightField() = default;
  /// nx × ny vertices, the first at (x0, y0), spacing `resolution` (m); heights zero.
  HeightField(double x0, double y0, double resolution, int nx, int ny);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  double resolution() const { return res_; }
  double xMax() const { return x0_ + res_ * (nx_ - 1); }
  double yMax() const { return y0_ + res_ * (ny_ - 1); }

  double& at(int i, int j) { return h_[static_cast<size_t>(j) * nx_ + i]; }
  double at(int i, int j) const { return h_[static_cast<size_t>(j) * nx_ + i]; }
  const std::vector<double>& heights() const { return h_; }  ///< row-major: index i + nx·j
  double minHeight() const;
  double maxHeight() const;

  bool contains(double x, double y) const;
  /// Bilinear height; throws std::out_of_range naming the point outside the grid.
  double height(double x, double y) const;
  /// Upward unit normal of the bilinear surface; throws like height().
  Eigen::Vector3d normal(double x, double y) const;
  /// ∂²h/∂x∂y of the bilinear patch (its ∂²h/∂x² and ∂²h/∂y² are zero); throws like height().
  double twist(double x, double y) const;
  /// Height without throwing: nullopt outside the grid.
  std::optional<double> tryHeight(double x, double y) const;

 private:
  // Cell (i, j) and fractions (tx, ty) of a point known to be inside.
  void locate(double x, double y, int& i, int& j, double& tx, double& ty) const;
  void requireInside(double x, double y) const;

  double x0_ = 0.0, y0_ = 0.0, res_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<double> h_;
};

}  // namespace walkex::terrain
