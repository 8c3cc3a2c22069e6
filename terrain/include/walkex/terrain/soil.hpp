// Soil parameters for the wheel–soil contact (Bekker pressure–sinkage, Janosi–Hanamoto shear)
// and where on the terrain which soil is.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace walkex::terrain {

/// SI units throughout. Bekker: p = (k_c/b + k_φ)·zⁿ with b the contact width. The defaults are
/// firm ground: dry sand (Wong) with k_φ raised to 50 MN/m^(n+2).
struct SoilParameters {
  double friction = 0.8;           ///< Coulomb μ of a rigid contact (base, cabin, shovel)
  double k_c = 990.0;              ///< cohesive modulus, N/m^(n+1)
  double k_phi = 5.0e7;            ///< frictional modulus, N/m^(n+2) (firm: docs/terrain.md)
  double n = 1.1;                  ///< sinkage exponent
  double cohesion = 1040.0;        ///< c, Pa
  double friction_angle = 0.4887;  ///< φ, rad (28°)
  double shear_modulus = 0.01;     ///< K of Janosi–Hanamoto, m
};

/// A patch of different soil: an ellipse or a polygon in the x–y plane.
struct SoilPatch {
  enum class Shape { kEllipse, kPolygon };
  Shape shape = Shape::kEllipse;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d semi_axes = Eigen::Vector2d::Ones();  ///< ellipse, m
  double rotation = 0.0;                                ///< ellipse, rad about z
  std::vector<Eigen::Vector2d> vertices;                ///< polygon, in order
  SoilParameters soil;

  bool contains(const Eigen::Vector2d& p) const;
};

/// Soil everywhere: the default, overridden by the last patch that contains the point.
struct SoilMap {
  SoilParameters ground;
  std::vector<SoilPatch> patches;

  const SoilParameters& at(double x, double y) const;
};

}  // namespace walkex::terrain
