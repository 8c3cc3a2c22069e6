#include "walkex/terrain/terrain_spec.hpp"

#include <cmath>

#include <numbers>

#include "walkex/common/config/yaml_reader.hpp"

namespace walkex::terrain {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

Feature FeatureSpec::feature() const {
  Feature f;
  f.kind = kind;
  f.position = position;
  f.height = height;
  f.size = size;
  f.edge = edge;
  f.direction = direction_deg * kDeg;
  f.length = length;
  f.width = width;
  f.ramp = ramp;
  f.mapped = mapped;
  return f;
}

double BaseShape::gradeX() const {
  return grade ? *grade * std::cos(*heading_deg * kDeg) : grade_x;
}
double BaseShape::gradeY() const {
  return grade ? *grade * std::sin(*heading_deg * kDeg) : grade_y;
}

SoilParameters SoilSpec::over(const SoilParameters& base) const {
  SoilParameters s = base;
  s.friction = friction.value_or(base.friction);
  s.k_c = k_c.value_or(base.k_c);
  s.k_phi = k_phi.value_or(base.k_phi);
  s.n = n.value_or(base.n);
  s.cohesion = cohesion.value_or(base.cohesion);
  // The file speaks degrees: the base's angle in degrees where the file does not give one.
  s.friction_angle = friction_angle_deg.value_or(base.friction_angle / kDeg) * kDeg;
  if (wheel_friction) {  // Janosi's limit A·c + W·tan φ made μ·W
    s.cohesion = 0.0;
    s.friction_angle = std::atan(*wheel_friction);
  }
  s.shear_modulus = shear_modulus.value_or(base.shear_modulus);
  return s;
}

SoilPatch MudPatchSpec::patch(const SoilParameters& ground) const {
  SoilPatch p;
  p.shape = shape;
  if (center) p.center = *center;
  if (semi_axes) p.semi_axes = *semi_axes;
  p.rotation = shape == SoilPatch::Shape::kEllipse ? rotation_deg * kDeg : 0.0;
  if (shape == SoilPatch::Shape::kPolygon) p.vertices = vertices;
  p.soil = soil.over(ground);
  return p;
}

void MudPatchSpec::validate(const config::Validation& v) const {
  if (shape == SoilPatch::Shape::kEllipse) {
    v.require(center && semi_axes, "", "expected center and semi_axes for an ellipse");
    v.require(semi_axes->minCoeff() > 0, "semi_axes", "expected positive semi-axes");
  } else {
    v.require(vertices.size() >= 3, "vertices", "expected at least 3 [x, y] vertices");
  }
}

std::vector<SoilPatch> TerrainSpec::mudPatches() const {
  std::vector<SoilPatch> patches;
  const SoilParameters g = ground();
  for (const MudPatchSpec& m : mud) patches.push_back(m.patch(g));
  return patches;
}

void TerrainSpec::validate(const config::Validation& v) const {
  const double cells = (x_max() - x_min()) / resolution * (y_max() - y_min()) / resolution;
  v.require(cells <= 2.5e7, "resolution",
            "expected at most 25 million cells over the extent, got " + std::to_string(cells));
  v.require(map.resolution == 0.0 || map.resolution >= resolution, "map.resolution",
            "expected 0 (same as the truth) or ≥ resolution");
  const auto bekker = [&](const SoilParameters& s, const std::string& key) {
    v.require(s.k_c > 0.0 || s.k_phi > 0.0, key, "expected k_c or k_phi to be positive");
  };
  bekker(ground(), "soil");
  const std::vector<SoilPatch> patches = mudPatches();
  for (std::size_t i = 0; i < patches.size(); ++i)
    bekker(patches[i].soil, "mud[" + std::to_string(i) + "].soil");
}

TerrainSpec parseTerrainSpec(const std::string& yaml_text, const std::string& source,
                             const std::vector<config::Override>& overrides) {
  TerrainSpec spec = config::parseConfig<TerrainSpec>(yaml_text, source, overrides);
  spec.source = source;
  return spec;
}

TerrainSpec loadTerrainSpec(const std::string& path,
                            const std::vector<config::Override>& overrides) {
  return parseTerrainSpec(config::readFileText(path), path, overrides);
}

}  // namespace walkex::terrain
