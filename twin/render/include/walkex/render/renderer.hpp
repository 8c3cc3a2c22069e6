// Offscreen OpenGL rendering of the twin on OSMesa (Mesa's llvmpipe: no X server, no GPU). The
// truth terrain is a lit mesh coloured by height, darker brown where its soil is a mud patch and
// orange where it differs from the planner's map (unmapped features); the machine is drawn from
// the URDF's visuals at a configuration; contact forces are arrows, the reference and executed base
// paths lines just above the ground.
//
// One instance, one thread (it owns an OSMesa context and makes it current for each frame). The
// terrain mesh is built once. Keeps references to the model and the terrain.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "walkex/model/model.hpp"
#include "walkex/render/camera.hpp"
#include "walkex/render/image.hpp"
#include "walkex/render/visuals.hpp"
#include "walkex/terrain/generate.hpp"

namespace walkex::render {

/// What one frame shows besides the terrain.
struct FrameState {
  Eigen::VectorXd q;  ///< the machine's configuration (model coordinates)
  bool draw_machine = true;
  std::array<Eigen::Vector3d, 4> contact_point{};  ///< per wheel, where it meets the ground
  std::array<Eigen::Vector3d, 4> contact_force{};  ///< N on the wheel (zero: no arrow)
  std::vector<Eigen::Vector3d> reference_path, executed_path;  ///< base positions
};

class Renderer {
 public:
  /// A frame of width × height pixels; the terrain drawn with at most `max_terrain_side` vertices
  /// along either side (every k-th height-field sample).
  Renderer(const model::Model& model, const terrain::Terrain& terrain, std::vector<Visual> visuals,
           int width, int height, int max_terrain_side = 300);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Image render(const FrameState& frame, View view);
  /// Where a world point fell in the last frame (pixels from the top left), if in front of it.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world) const;

  /// The colours the terrain is drawn with (before lighting), for tests of what is where.
  static Eigen::Vector3f heightColour(double height, double low, double high);
  static Eigen::Vector3f mudColour();
  static Eigen::Vector3f unmappedColour();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace walkex::render
