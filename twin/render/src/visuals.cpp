#include "walkex/render/visuals.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

namespace walkex::render {

std::vector<Visual> loadVisuals(const model::Model& model, const std::string& urdf_path) {
  std::ifstream in(urdf_path);
  if (!in) throw std::runtime_error(urdf_path + ": cannot be opened for reading");
  std::stringstream text;
  text << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text.str());
  if (!urdf) throw std::runtime_error(urdf_path + ": not a URDF urdfdom can read");
  std::vector<Visual> out;
  for (const auto& [name, link] : urdf->links_) {
    if (!model.hasFrame(name)) continue;  // (the model's frames are its links: none is missing)
    for (const urdf::VisualSharedPtr& v : link->visual_array) {
      if (!v || !v->geometry) continue;
      Visual vis;
      vis.frame = model.frameId(name);
      const urdf::Pose& o = v->origin;
      vis.origin = Eigen::Translation3d(o.position.x, o.position.y, o.position.z) *
                   Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z);
      if (const auto* b = dynamic_cast<const urdf::Box*>(v->geometry.get())) {
        vis.shape = Visual::Shape::kBox;
        vis.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
      } else if (const auto* c = dynamic_cast<const urdf::Cylinder*>(v->geometry.get())) {
        vis.shape = Visual::Shape::kCylinder;
        vis.size = Eigen::Vector3d(c->radius, c->radius, c->length);
        vis.wheel = name.ends_with("_WHEEL_LINK");
      } else if (const auto* s = dynamic_cast<const urdf::Sphere*>(v->geometry.get())) {
        vis.shape = Visual::Shape::kSphere;
        vis.size = Eigen::Vector3d::Constant(s->radius);
      } else {
        continue;  // meshes: the HEAP description has none
      }
      out.push_back(vis);
    }
  }
  return out;
}

}  // namespace walkex::render
