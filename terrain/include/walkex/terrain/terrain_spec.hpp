// A terrain described in YAML (assets/terrain/*.yaml): extent and resolution, a base shape,
// seeded fractal noise, soil and mud patches, and terrain features that the planner's map may or
// may not contain. Field reference: docs/terrain.md.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walkex/common/config/field.hpp"
#include "walkex/terrain/soil.hpp"

namespace walkex::terrain {

struct BaseShape {
  enum class Kind { kFlat, kSlope, kHills };
  Kind shape = Kind::kFlat;
  double grade_x = 0.0, grade_y = 0.0;        ///< slope: dz/dx, dz/dy
  std::optional<double> grade, heading_deg;   ///< slope, the other way: rise per metre uphill
  double amplitude = 0.0, wavelength = 10.0;  ///< hills: peak height (m), wavelength (m)
  /// The slope's dz/dx and dz/dy, from grade_x/grade_y or from grade and heading_deg.
  double gradeX() const;
  double gradeY() const;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(shape).optional());
    a(WALKEX_FIELD(grade_x).in(-1.0, 1.0).optional().doc("slope: dz/dx"));
    a(WALKEX_FIELD(grade_y).in(-1.0, 1.0).optional().doc("slope: dz/dy"));
    a(WALKEX_FIELD(grade).in(0.0, 1.0).optional().doc("slope: rise per metre uphill"));
    a(WALKEX_FIELD(heading_deg)
          .in(-360.0, 360.0)
          .optional()
          .doc("slope: the uphill direction, counter-clockwise from +x"));
    a(WALKEX_FIELD(amplitude).in(-20.0, 20.0).optional().units("m").doc("hills: peak height"));
    a(WALKEX_FIELD(wavelength).above(0.0, 1e4).optional().units("m").doc("hills"));
  }
  void validate(const config::Validation& v) const {
    v.require(grade.has_value() == heading_deg.has_value(), grade ? "grade" : "heading_deg",
              "expected grade and heading_deg together");
    v.require(!grade || (grade_x == 0.0 && grade_y == 0.0), "grade",
              "expected either grade_x/grade_y or grade with heading_deg, not both");
  }
};

/// Fractal (fBm) gradient noise: octaves of doubling frequency and halving amplitude.
struct NoiseSpec {
  double amplitude = 0.0;   ///< m, of the first octave
  double wavelength = 2.0;  ///< m, of the first octave
  int octaves = 1;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(amplitude).in(0.0, 10.0).optional().units("m").doc("of the first octave"));
    a(WALKEX_FIELD(wavelength).above(0.0, 1e4).optional().units("m").doc("of the first octave"));
    a(WALKEX_FIELD(octaves).in(1, 12).optional());
  }
};

struct Feature {
  enum class Kind { kGaussianBump, kFlatTopBump, kStepEdge, kRock, kBox, kTrench };
  Kind kind = Kind::kGaussianBump;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double height = 0.1;     ///< m (negative: a dip); trench: its depth, dug down
  double size = 0.3;       ///< Gaussian σ; flat-top and rock radius; step ramp width (m)
  double edge = 0.1;       ///< flat-top: width of its cosine flank (m)
  double direction = 0.0;  ///< step: rad about z of the uphill normal; box, trench: of `length`
  double length = 0.0;     ///< box, trench: along `direction`; step: along its edge (0: endless)
  double width = 0.0;      ///< box, trench: across
  double ramp = 0.0;       ///< box, trench: m over which its sides run out (0: vertical)
  bool mapped = false;     ///< true: the planner's map has it too
};

/// A feature as the file gives it (`features` list): direction in degrees.
struct FeatureSpec {
  Feature::Kind kind = Feature::Kind::kGaussianBump;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double height = 0.1, size = 0.3, edge = 0.1;
  double direction_deg = 0.0;
  double length = 0.0, width = 0.0, ramp = 0.0;
  bool mapped = false;
  Feature feature() const;
  bool boxLike() const { return kind == Feature::Kind::kBox || kind == Feature::Kind::kTrench; }
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(kind));
    a(WALKEX_FIELD(position).units("m"));
    a(WALKEX_FIELD(height).in(-5.0, 5.0).optional().units("m").doc("negative: a dip"));
    a(WALKEX_FIELD(size)
          .above(0.0, 100.0)
          .optional()
          .units("m")
          .doc("Gaussian σ; flat-top and rock radius; step ramp width"));
    a(WALKEX_FIELD(edge).above(0.0, 100.0).optional().units("m").doc("flat-top: its flank"));
    a(WALKEX_FIELD(direction_deg)
          .in(-360.0, 360.0)
          .optional()
          .doc("step: of the uphill normal about z; box, trench: of its length"));
    a(WALKEX_FIELD(length).in(0.0, 1e4).optional().units("m").doc(
        "box, trench: along direction_deg; step: of its edge (0: endless)"));
    a(WALKEX_FIELD(width).in(0.0, 1e4).optional().units("m").doc("box, trench: across"));
    a(WALKEX_FIELD(ramp)
          .in(0.0, 100.0)
          .optional()
          .units("m")
          .doc("box, trench: its sides run out over this (0: vertical)"));
    a(WALKEX_FIELD(mapped).optional().doc("the planner's map has it too"));
  }
  void validate(const config::Validation& v) const {
    v.require(!boxLike() || (length > 0.0 && width > 0.0), length > 0.0 ? "width" : "length",
              "expected a positive length and width for a box or trench");
    v.require(kind != Feature::Kind::kTrench || height > 0.0, "height",
              "expected a trench's depth, positive (it is dug down)");
    v.require(boxLike() || kind == Feature::Kind::kStepEdge || (length == 0.0 && width == 0.0),
              "length", "expected length and width only on a box, trench or step_edge");
  }
};

/// Features drawn with the seed: `count` of one kind, uniform in the given ranges.
struct FeatureRange {
  Feature::Kind kind = Feature::Kind::kGaussianBump;
  int count = 0;
  Eigen::Vector2d x{0, 0}, y{0, 0}, height{0.05, 0.1}, size{0.2, 0.4};
  bool mapped = false;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(kind));
    a(WALKEX_FIELD(count).in(0, 10000));
    a(WALKEX_FIELD(x).units("m").doc("[min, max]"));
    a(WALKEX_FIELD(y).units("m").doc("[min, max]"));
    a(WALKEX_FIELD(height).optional().units("m").doc("[min, max]"));
    a(WALKEX_FIELD(size).optional().units("m").doc("[min, max], min > 0"));
    a(WALKEX_FIELD(mapped).optional());
  }
  void validate(const config::Validation& v) const {
    v.require(size[0] > 0 && size[1] >= size[0], "size", "expected 0 < min ≤ max");
    v.require(x[1] >= x[0] && y[1] >= y[0] && height[1] >= height[0], "",
              "expected [min, max] with min ≤ max");
    v.require(kind != Feature::Kind::kBox && kind != Feature::Kind::kTrench, "kind",
              "expected a bump, rock or step (boxes and trenches go in `features`)");
  }
};

/// Soil keys as the file gives them: in `soil` over the defaults (firm ground), in a mud patch's
/// `soil` over the ground's (a key not given is the ground's).
struct SoilSpec {
  std::optional<double> friction, k_c, k_phi, n, cohesion, friction_angle_deg, shear_modulus;
  /// A plain tyre–ground μ: the shear limit made μ·W (cohesion 0, φ = atan μ; docs/terrain.md).
  std::optional<double> wheel_friction;
  SoilParameters over(const SoilParameters& base) const;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(friction).in(0.0, 5.0).optional().doc("Coulomb μ of a rigid contact"));
    a(WALKEX_FIELD(wheel_friction)
          .in(0.0, 5.0)
          .optional()
          .doc("a plain wheel μ: cohesion 0 and friction_angle_deg = atan μ"));
    a(WALKEX_FIELD(k_c).in(0.0, HUGE_VAL).optional().units("N/m^(n+1)").doc("Bekker cohesive"));
    a(WALKEX_FIELD(k_phi).in(0.0, HUGE_VAL).optional().units("N/m^(n+2)").doc("Bekker frictional"));
    a(WALKEX_FIELD(n).above(0.0, 3.0).optional().doc("sinkage exponent"));
    a(WALKEX_FIELD(cohesion).in(0.0, HUGE_VAL).optional().units("Pa"));
    a(WALKEX_FIELD(friction_angle_deg).in(0.0, 89.0).optional().doc("φ"));
    a(WALKEX_FIELD(shear_modulus)
          .above(0.0, 10.0)
          .optional()
          .units("m")
          .doc("K of Janosi–Hanamoto"));
  }
  void validate(const config::Validation& v) const {
    v.require(!wheel_friction || (!cohesion && !friction_angle_deg), "wheel_friction",
              "expected wheel_friction or cohesion/friction_angle_deg, not both");
  }
};

/// A mud patch as the file gives it: an ellipse (center, semi_axes, rotation) or a polygon.
struct MudPatchSpec {
  SoilPatch::Shape shape = SoilPatch::Shape::kEllipse;
  std::optional<Eigen::Vector2d> center, semi_axes;
  double rotation_deg = 0.0;
  std::vector<Eigen::Vector2d> vertices;
  SoilSpec soil;
  SoilPatch patch(const SoilParameters& ground) const;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(shape).optional());
    a(WALKEX_FIELD(center).optional().units("m").doc("ellipse"));
    a(WALKEX_FIELD(semi_axes).optional().units("m").doc("ellipse, positive"));
    a(WALKEX_FIELD(rotation_deg).optional().doc("ellipse, about z"));
    a(WALKEX_FIELD(vertices).optional().units("m").doc("polygon: at least 3 [x, y], in order"));
    a(WALKEX_FIELD(soil).doc("over the ground's soil"));
  }
  void validate(const config::Validation& v) const;
};

/// What the planner is given.
struct MapSpec {
  double resolution = 0.0;       ///< m; 0: the truth's resolution
  double elevation_noise = 0.0;  ///< std of height errors, m
  bool flat_ground = false;      ///< the map is the plane z = 0
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(resolution)
          .in(0.0, 100.0)
          .optional()
          .units("m")
          .doc("0: the truth's; else ≥ the truth's"));
    a(WALKEX_FIELD(elevation_noise).in(0.0, 10.0).optional().units("m").doc("σ of height errors"));
    a(WALKEX_FIELD(flat_ground).optional().doc("the map is the plane z = 0"));
  }
};

struct TerrainSpec {
  std::string source;
  struct Extent {
    Eigen::Vector2d x{-10, 10}, y{-10, 10};  ///< [min, max], m
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(x).units("m").doc("[min, max]"));
      a(WALKEX_FIELD(y).units("m").doc("[min, max]"));
    }
    void validate(const config::Validation& v) const {
      v.require(x[1] > x[0], "x", "expected min < max");
      v.require(y[1] > y[0], "y", "expected min < max");
    }
  } extent;
  double resolution = 0.1;  ///< m
  BaseShape base;
  NoiseSpec noise;
  SoilSpec soil;
  std::vector<MudPatchSpec> mud;
  std::vector<FeatureSpec> features;
  std::vector<FeatureRange> random_features;
  MapSpec map;

  double x_min() const { return extent.x[0]; }
  double x_max() const { return extent.x[1]; }
  double y_min() const { return extent.y[0]; }
  double y_max() const { return extent.y[1]; }
  SoilParameters ground() const { return soil.over(SoilParameters{}); }
  std::vector<SoilPatch> mudPatches() const;

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(extent).optional());
    a(WALKEX_FIELD(resolution).above(0.0, 100.0).optional().units("m"));
    a(WALKEX_FIELD(base).optional());
    a(WALKEX_FIELD(noise).optional());
    a(WALKEX_FIELD(soil).optional().doc("the ground's soil (firm ground by default)"));
    a(WALKEX_FIELD(mud).optional().doc("patches of other soil; the last one containing a point"));
    a(WALKEX_FIELD(features).optional());
    a(WALKEX_FIELD(random_features).optional().doc("features drawn with the seed"));
    a(WALKEX_FIELD(map).optional().doc("what the planner is given"));
  }
  void validate(const config::Validation& v) const;
};

/// Parses YAML text; `source` names it in errors. Unknown keys, wrong types, non-finite or
/// out-of-range values throw ConfigError with the line and the field's path.
TerrainSpec parseTerrainSpec(const std::string& yaml_text, const std::string& source,
                             const std::vector<config::Override>& overrides = {});
/// `overrides`: values over the file's (`walkex run --set terrain.…`).
TerrainSpec loadTerrainSpec(const std::string& path,
                            const std::vector<config::Override>& overrides = {});

}  // namespace walkex::terrain

namespace walkex::config {

template <>
struct EnumWords<terrain::BaseShape::Kind> {
  using K = terrain::BaseShape::Kind;
  static constexpr std::pair<K, const char*> kWords[] = {
      {K::kFlat, "flat"}, {K::kSlope, "slope"}, {K::kHills, "hills"}};
};
template <>
struct EnumWords<terrain::Feature::Kind> {
  using K = terrain::Feature::Kind;
  static constexpr std::pair<K, const char*> kWords[] = {{K::kGaussianBump, "gaussian_bump"},
                                                         {K::kFlatTopBump, "flat_top_bump"},
                                                         {K::kStepEdge, "step_edge"},
                                                         {K::kRock, "rock"},
                                                         {K::kBox, "box"},
                                                         {K::kTrench, "trench"}};
};
template <>
struct EnumWords<terrain::SoilPatch::Shape> {
  using S = terrain::SoilPatch::Shape;
  static constexpr std::pair<S, const char*> kWords[] = {{S::kEllipse, "ellipse"},
                                                         {S::kPolygon, "polygon"}};
};

}  // namespace walkex::config
