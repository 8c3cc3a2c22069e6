#include "walkex/terrain/terrain_spec.hpp"

#include <fstream>
#include <numbers>
#include <sstream>

#include "strict_yaml.hpp"

namespace walkex::terrain {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

SoilParameters readSoil(const detail::StrictYaml& y, const YAML::Node& n, const std::string& path,
                        const SoilParameters& base) {
  y.allowKeys(n, path,
              {"friction", "k_c", "k_phi", "n", "cohesion", "friction_angle_deg", "shear_modulus"});
  SoilParameters s = base;
  s.friction = y.number(n, "friction", path, s.friction, 0.0, 5.0);
  s.k_c = y.number(n, "k_c", path, s.k_c, 0.0);
  s.k_phi = y.number(n, "k_phi", path, s.k_phi, 0.0);
  s.n = y.number(n, "n", path, s.n, 0.0, 3.0, true);
  s.cohesion = y.number(n, "cohesion", path, s.cohesion, 0.0);
  s.friction_angle =
      y.number(n, "friction_angle_deg", path, s.friction_angle / kDeg, 0.0, 89.0) * kDeg;
  s.shear_modulus = y.number(n, "shear_modulus", path, s.shear_modulus, 0.0, 10.0, true);
  if (s.k_c == 0.0 && s.k_phi == 0.0) y.fail(n, path, "expected k_c or k_phi to be positive");
  return s;
}

Feature::Kind readKind(const detail::StrictYaml& y, const YAML::Node& n, const std::string& path) {
  const std::string k = y.text(n, path);
  if (k == "gaussian_bump") return Feature::Kind::kGaussianBump;
  if (k == "flat_top_bump") return Feature::Kind::kFlatTopBump;
  if (k == "step_edge") return Feature::Kind::kStepEdge;
  if (k == "rock") return Feature::Kind::kRock;
  y.fail(n, path, "expected gaussian_bump, flat_top_bump, step_edge or rock, got '" + k + "'");
}

bool readBool(const detail::StrictYaml& y, const YAML::Node& parent, const char* key,
              const std::string& path, bool def) {
  const YAML::Node n = parent[key];
  if (!n) return def;
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    y.fail(n, path + "." + key, "expected true or false, got '" + n.Scalar() + "'");
  }
}

}  // namespace

TerrainSpec parseTerrainSpec(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throwSpecError(source, e.mark.line + 1, "YAML", "malformed: " + e.msg);
  }
  const detail::StrictYaml y(source);
  TerrainSpec spec;
  spec.source = source;
  if (!root.IsMap()) y.fail(root, "document", "expected a map (see docs/terrain.md)");
  y.allowKeys(root, "",
              {"extent", "resolution", "base", "noise", "soil", "mud", "features",
               "random_features", "map"});

  if (const YAML::Node e = root["extent"]) {
    y.allowKeys(e, "extent", {"x", "y"});
    if (!e["x"] || !e["y"]) y.fail(e, "extent", "expected both x: [min, max] and y: [min, max]");
    const Eigen::Vector2d x = y.pair(e["x"], "extent.x"), yy = y.pair(e["y"], "extent.y");
    if (!(x[1] > x[0])) y.fail(e["x"], "extent.x", "expected min < max");
    if (!(yy[1] > yy[0])) y.fail(e["y"], "extent.y", "expected min < max");
    spec.x_min = x[0];
    spec.x_max = x[1];
    spec.y_min = yy[0];
    spec.y_max = yy[1];
  }
  spec.resolution = y.number(root, "resolution", "", spec.resolution, 0.0, 100.0, true);
  const double cells =
      (spec.x_max - spec.x_min) / spec.resolution * (spec.y_max - spec.y_min) / spec.resolution;
  if (cells > 2.5e7)
    y.fail(root["resolution"] ? root["resolution"] : root, "resolution",
           "expected at most 25 million cells over the extent, got " + std::to_string(cells));

  if (const YAML::Node b = root["base"]) {
    y.allowKeys(b, "base", {"shape", "grade_x", "grade_y", "amplitude", "wavelength"});
    const std::string shape = b["shape"] ? y.text(b["shape"], "base.shape") : "flat";
    if (shape == "flat")
      spec.base.kind = BaseShape::Kind::kFlat;
    else if (shape == "slope")
      spec.base.kind = BaseShape::Kind::kSlope;
    else if (shape == "hills")
      spec.base.kind = BaseShape::Kind::kHills;
    else
      y.fail(b["shape"], "base.shape", "expected flat, slope or hills, got '" + shape + "'");
    spec.base.grade_x = y.number(b, "grade_x", "base", 0.0, -1.0, 1.0);
    spec.base.grade_y = y.number(b, "grade_y", "base", 0.0, -1.0, 1.0);
    spec.base.amplitude = y.number(b, "amplitude", "base", 0.0, -20.0, 20.0);
    spec.base.wavelength = y.number(b, "wavelength", "base", 10.0, 0.0, 1e4, true);
  }
  if (const YAML::Node n = root["noise"]) {
    y.allowKeys(n, "noise", {"amplitude", "wavelength", "octaves"});
    spec.noise.amplitude = y.number(n, "amplitude", "noise", 0.0, 0.0, 10.0);
    spec.noise.wavelength = y.number(n, "wavelength", "noise", 2.0, 0.0, 1e4, true);
    const double oct = y.number(n, "octaves", "noise", 1.0, 1.0, 12.0);
    if (oct != std::floor(oct)) y.fail(n["octaves"], "noise.octaves", "expected a whole number");
    spec.noise.octaves = static_cast<int>(oct);
  }
  if (const YAML::Node s = root["soil"]) spec.ground = readSoil(y, s, "soil", spec.ground);

  if (const YAML::Node mud = root["mud"]) {
    if (!mud.IsSequence()) y.fail(mud, "mud", "expected a list of patches");
    for (size_t i = 0; i < mud.size(); ++i) {
      const std::string p = "mud[" + std::to_string(i) + "]";
      const YAML::Node m = mud[i];
      y.allowKeys(m, p, {"shape", "center", "semi_axes", "rotation_deg", "vertices", "soil"});
      SoilPatch patch;
      const std::string shape = m["shape"] ? y.text(m["shape"], p + ".shape") : "ellipse";
      if (shape == "ellipse") {
        patch.shape = SoilPatch::Shape::kEllipse;
        if (!m["center"] || !m["semi_axes"])
          y.fail(m, p, "expected center and semi_axes for an ellipse");
        patch.center = y.pair(m["center"], p + ".center");
        patch.semi_axes = y.pair(m["semi_axes"], p + ".semi_axes");
        if (!(patch.semi_axes.minCoeff() > 0))
          y.fail(m["semi_axes"], p + ".semi_axes", "expected positive semi-axes");
        patch.rotation = y.number(m, "rotation_deg", p, 0.0) * kDeg;
      } else if (shape == "polygon") {
        patch.shape = SoilPatch::Shape::kPolygon;
        const YAML::Node v = m["vertices"];
        if (!v || !v.IsSequence() || v.size() < 3)
          y.fail(v ? v : m, p + ".vertices", "expected at least 3 [x, y] vertices");
        for (size_t k = 0; k < v.size(); ++k)
          patch.vertices.push_back(y.pair(v[k], p + ".vertices[" + std::to_string(k) + "]"));
      } else {
        y.fail(m["shape"], p + ".shape", "expected ellipse or polygon, got '" + shape + "'");
      }
      if (!m["soil"]) y.fail(m, p + ".soil", "missing (a mud patch needs its soil parameters)");
      patch.soil = readSoil(y, m["soil"], p + ".soil", spec.ground);
      spec.mud.push_back(patch);
    }
  }

  if (const YAML::Node fs = root["features"]) {
    if (!fs.IsSequence()) y.fail(fs, "features", "expected a list");
    for (size_t i = 0; i < fs.size(); ++i) {
      const std::string p = "features[" + std::to_string(i) + "]";
      const YAML::Node f = fs[i];
      y.allowKeys(f, p, {"kind", "position", "height", "size", "edge", "direction_deg", "mapped"});
      Feature feat;
      if (!f["kind"] || !f["position"]) y.fail(f, p, "expected kind and position");
      feat.kind = readKind(y, f["kind"], p + ".kind");
      feat.position = y.pair(f["position"], p + ".position");
      feat.height = y.number(f, "height", p, feat.height, -5.0, 5.0);
      feat.size = y.number(f, "size", p, feat.size, 0.0, 100.0, true);
      feat.edge = y.number(f, "edge", p, feat.edge, 0.0, 100.0, true);
      feat.direction = y.number(f, "direction_deg", p, 0.0) * kDeg;
      feat.mapped = readBool(y, f, "mapped", p, false);
      spec.features.push_back(feat);
    }
  }

  if (const YAML::Node rs = root["random_features"]) {
    if (!rs.IsSequence()) y.fail(rs, "random_features", "expected a list");
    for (size_t i = 0; i < rs.size(); ++i) {
      const std::string p = "random_features[" + std::to_string(i) + "]";
      const YAML::Node r = rs[i];
      y.allowKeys(r, p, {"kind", "count", "x", "y", "height", "size", "mapped"});
      FeatureRange range;
      if (!r["kind"] || !r["count"] || !r["x"] || !r["y"])
        y.fail(r, p, "expected kind, count, x and y");
      range.kind = readKind(y, r["kind"], p + ".kind");
      const double count = y.number(r, "count", p, 0.0, 0.0, 10000.0);
      if (count != std::floor(count)) y.fail(r["count"], p + ".count", "expected a whole number");
      range.count = static_cast<int>(count);
      range.x = y.pair(r["x"], p + ".x");
      range.y = y.pair(r["y"], p + ".y");
      if (r["height"]) range.height = y.pair(r["height"], p + ".height");
      if (r["size"]) range.size = y.pair(r["size"], p + ".size");
      if (!(range.size[0] > 0) || range.size[1] < range.size[0])
        y.fail(r["size"] ? r["size"] : r, p + ".size", "expected 0 < min ≤ max");
      if (range.x[1] < range.x[0] || range.y[1] < range.y[0] || range.height[1] < range.height[0])
        y.fail(r, p, "expected [min, max] with min ≤ max");
      range.mapped = readBool(y, r, "mapped", p, false);
      spec.random_features.push_back(range);
    }
  }

  if (const YAML::Node m = root["map"]) {
    y.allowKeys(m, "map", {"resolution", "elevation_noise", "flat_ground"});
    spec.map.resolution = y.number(m, "resolution", "map", 0.0, 0.0, 100.0);
    if (spec.map.resolution != 0.0 && spec.map.resolution < spec.resolution)
      y.fail(m["resolution"], "map.resolution", "expected 0 (same as the truth) or ≥ resolution");
    spec.map.elevation_noise = y.number(m, "elevation_noise", "map", 0.0, 0.0, 10.0);
    spec.map.flat_ground = readBool(y, m, "flat_ground", "map", false);
  }
  return spec;
}

TerrainSpec loadTerrainSpec(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwSpecError(path, 0, "file", "cannot be opened for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseTerrainSpec(ss.str(), path);
}

}  // namespace walkex::terrain
