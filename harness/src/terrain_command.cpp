#include "walkex/harness/terrain_command.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "walkex/terrain/export.hpp"
#include "walkex/terrain/generate.hpp"

namespace walkex::harness {
namespace {

nlohmann::json describe(const terrain::HeightField& f, const std::string& stem) {
  return {{"files", {stem + ".pgm", stem + ".png", stem + ".csv"}},
          {"origin_m", {f.x0(), f.y0()}},
          {"resolution_m", f.resolution()},
          {"size", {f.nx(), f.ny()}},
          {"min_height_m", f.minHeight()},
          {"max_height_m", f.maxHeight()}};
}

const char* kindName(terrain::Feature::Kind k) {
  switch (k) {
    case terrain::Feature::Kind::kGaussianBump:
      return "gaussian_bump";
    case terrain::Feature::Kind::kFlatTopBump:
      return "flat_top_bump";
    case terrain::Feature::Kind::kStepEdge:
      return "step_edge";
    case terrain::Feature::Kind::kRock:
      return "rock";
    case terrain::Feature::Kind::kBox:
      return "box";
    case terrain::Feature::Kind::kTrench:
      return "trench";
  }
  return "?";
}

}  // namespace

std::string runTerrainCommand(const TerrainCommand& cmd) {
  const terrain::TerrainSpec spec = terrain::loadTerrainSpec(cmd.spec_path);
  const terrain::Terrain t = terrain::generate(spec, cmd.seed);
  std::filesystem::create_directories(cmd.out_dir);
  const auto out = [&](const std::string& name) {
    return (std::filesystem::path(cmd.out_dir) / name).string();
  };
  for (const auto& [field, stem] : {std::pair{&t.truth, "truth"}, std::pair{&t.map, "map"}}) {
    terrain::writePgm16(*field, out(std::string(stem) + ".pgm"));
    terrain::writePng16(*field, out(std::string(stem) + ".png"));
    terrain::writeCsv(*field, out(std::string(stem) + ".csv"));
  }
  nlohmann::json j;
  j["spec"] = cmd.spec_path;
  j["seed"] = cmd.seed;
  j["truth"] = describe(t.truth, "truth");
  j["map"] = describe(t.map, "map");
  j["mud_patches"] = spec.mud.size();
  j["features"] = nlohmann::json::array();
  int unmapped = 0;
  for (const auto& f : t.features) {
    j["features"].push_back({{"kind", kindName(f.kind)},
                             {"position_m", {f.position.x(), f.position.y()}},
                             {"height_m", f.height},
                             {"size_m", f.size},
                             {"mapped", f.mapped}});
    unmapped += !f.mapped;
  }
  const std::string json_path = out("terrain.json");
  {
    std::ofstream o(json_path + ".tmp");
    o << j.dump(2) << "\n";
    if (!o) throw std::runtime_error(json_path + ": write failed");
  }
  std::filesystem::rename(json_path + ".tmp", json_path);
  std::ostringstream os;
  os << "terrain " << cmd.spec_path << " seed " << cmd.seed << ": truth " << t.truth.nx() << "×"
     << t.truth.ny() << " at " << t.truth.resolution() << " m, heights [" << t.truth.minHeight()
     << ", " << t.truth.maxHeight() << "] m; map " << t.map.nx() << "×" << t.map.ny() << " at "
     << t.map.resolution() << " m; " << t.features.size() << " features (" << unmapped
     << " unmapped), " << spec.mud.size() << " mud patches → " << cmd.out_dir << "/\n";
  return os.str();
}

}  // namespace walkex::harness
