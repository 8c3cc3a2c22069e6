// Model construction from URDF (+ machine.yaml). The tree is walked depth-first so that every
// body comes after its parent; coordinates follow the URDF's document order of joints instead
// (urdfdom keeps joints in a name-sorted map, so that order comes from tinyxml2).
#include "walkex/model/load.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/model/errors.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::model {

namespace {

constexpr double kMaxLinkMassKg = 1e6;

/// The URDF's text, with the checks of every file the project reads whole (a folder, a device, a
/// file over 64 MiB refused by name).
std::string readFile(const std::string& path) {
  try {
    return walkex::config::readFileText(path);
  } catch (const ConfigError& e) {
    throw ModelError(e.what());  // the same "<file>: file: <what>" form
  }
}

/// Collects urdfdom's console_bridge messages so that they go into the exception, not stderr.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

/// What tinyxml2 tells us that urdfdom does not: lines and document order.
struct XmlIndex {
  std::unordered_map<std::string, int> link_line;
  std::unordered_map<std::string, int> joint_line;
  std::unordered_map<std::string, int> joint_order;
};

XmlIndex indexXml(const std::string& xml, const std::string& src) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    const char* err = doc.ErrorStr();
    throwModelError(src, doc.ErrorLineNum(), "XML",
                    std::string("malformed (") + (err ? err : "parse error") + ")");
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throwModelError(src, 1, "<robot>", "expected a <robot> root element");
  XmlIndex idx;
  int order = 0;
  for (auto* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    if (std::string(e->Name()) == "link") idx.link_line[name] = e->GetLineNum();
    if (std::string(e->Name()) == "joint") {
      idx.joint_line[name] = e->GetLineNum();
      idx.joint_order[name] = order++;
    }
  }
  return idx;
}

Eigen::Matrix3d toRotation(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}
Eigen::Vector3d toVector(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

/// Mass properties accumulated in a body's frame: mass, first moment, inertia about the origin.
struct MassAccumulator {
  double m = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_origin = Eigen::Matrix3d::Zero();

  void add(double mass, const Eigen::Vector3d& c, const Eigen::Matrix3d& I_c) {
    m += mass;
    first += mass * c;
    I_origin += I_c + mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
};

}  // namespace

/// Builds a Model; private access to Model through friendship.
class ModelBuilder {
 public:
  ModelBuilder(const std::string& xml, std::string src, const MachineConfig* machine)
      : xml_(xml), src_(std::move(src)), machine_(machine) {}

  Model build() {
    xmlidx_ = indexXml(xml_, src_);
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf_ = urdf::parseURDF(xml_);
    console_bridge::restorePreviousOutputHandler();
    if (!urdf_)
      throwModelError(src_, 0, "<robot>",
                      "urdfdom rejected the robot" +
                          (handler.messages.empty() ? std::string() : ": " + handler.messages));
    model_.name_ = urdf_->getName();
    model_.source_ = src_;
    checkLinks();
    collectJoints();
    walk(urdf_->getRoot(), /*body=*/-1, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
    finishBodies();
    resolveMimics();
    findLegs();
    if (machine_)
      applyMachine();
    else
      applyUrdfLimits();
    buildNominal();
    return std::move(model_);
  }

 private:
  int linkLine(const std::string& name) const {
    auto it = xmlidx_.link_line.find(name);
    return it == xmlidx_.link_line.end() ? 0 : it->second;
  }
  int jointLine(const std::string& name) const {
    auto it = xmlidx_.joint_line.find(name);
    return it == xmlidx_.joint_line.end() ? 0 : it->second;
  }

  void checkLinks() {
    std::vector<urdf::LinkSharedPtr> links;
    urdf_->getLinks(links);
    for (const auto& link : links) {
      if (!link->inertial) continue;
      const auto& in = *link->inertial;
      const std::string el = "link '" + link->name + "' <inertial>";
      // A link of a machine like this weighs grams to tonnes; 1e308 kg passed before and made
      // every dynamics figure meaningless.
      if (!(in.mass > 0.0 && in.mass <= kMaxLinkMassKg))
        throwModelError(src_, linkLine(link->name), el + " <mass>",
                        "expected a mass in (0, 1e6] kg, got " + std::to_string(in.mass));
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I, Eigen::EigenvaluesOnly);
      if (!I.allFinite() || !(es.eigenvalues().minCoeff() > 0.0))
        throwModelError(src_, linkLine(link->name), el + " <inertia>",
                        "expected a positive-definite inertia tensor (smallest eigenvalue " +
                            std::to_string(es.eigenvalues().minCoeff()) + ")");
      // A rigid body's principal moments obey the triangle inequality (I₁ ≤ I₂ + I₃): a tensor
      // that does not is no mass distribution at all.
      const Eigen::Vector3d p = es.eigenvalues();  // ascending
      if (!(p[2] <= (p[0] + p[1]) * (1.0 + 1e-9)))
        throwModelError(src_, linkLine(link->name), el + " <inertia>",
                        "principal moments " + std::to_string(p[0]) + ", " + std::to_string(p[1]) +
                            ", " + std::to_string(p[2]) +
                            " break the triangle inequality (the largest must not exceed the sum "
                            "of the others)");
    }
  }

  void collectJoints() {
    for (const auto& [name, j] : urdf_->joints_) {
      // urdfdom and the XML index read the same text; a name they read differently (an
      // unescaped '&', an entity) has no document order or line to go by.
      if (!xmlidx_.joint_order.count(name))
        throwModelError(src_, 0, "joint '" + name + "'",
                        "expected a name that reads the same to every XML reader (an unescaped "
                        "'&' or an entity in it?)");
      switch (j->type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC:
        case urdf::Joint::FIXED:
          break;
        default:
          throwModelError(src_, jointLine(name), "joint '" + name + "'",
                          "expected type revolute, continuous, prismatic or fixed");
      }
      if (j->type != urdf::Joint::FIXED && toVector(j->axis).norm() < 1e-12)
        throwModelError(src_, jointLine(name), "joint '" + name + "' <axis>",
                        "expected a non-zero axis");
    }
    // Independent coordinates: movable, non-mimic joints in document order.
    std::vector<std::pair<int, std::string>> ordered;
    for (const auto& [name, j] : urdf_->joints_) {
      if (j->type == urdf::Joint::FIXED || j->mimic) continue;
      ordered.emplace_back(xmlidx_.joint_order.at(name), name);
    }
    std::sort(ordered.begin(), ordered.end());
    for (const auto& [order, name] : ordered) {
      const auto& uj = urdf_->joints_.at(name);
      Joint j;
      j.name = name;
      j.type = uj->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
      j.continuous = uj->type == urdf::Joint::CONTINUOUS;
      j.q_index = 7 + static_cast<int>(model_.joints_.size());
      j.u_index = 6 + static_cast<int>(model_.joints_.size());
      j.index = static_cast<int>(model_.joints_.size());
      joint_index_[name] = static_cast<int>(model_.joints_.size());
      model_.joints_.push_back(j);
    }
    model_.nq_ = 7 + static_cast<int>(model_.joints_.size());
    model_.nu_ = 6 + static_cast<int>(model_.joints_.size());
  }

  /// Depth-first walk. `body` is the body the link belongs to; (R, p) the link frame in it.
  void walk(const urdf::LinkConstSharedPtr& link, int body, const Eigen::Matrix3d& R,
            const Eigen::Vector3d& p) {
    if (body < 0) {  // the root link is the floating base
      body = newBody(link->name, "", -1);
    }
    Frame f;
    f.name = link->name;
    f.body = body;
    f.R_body_frame = R;
    f.p_body_frame = p;
    model_.frames_.push_back(f);
    if (link->inertial) {
      const auto& in = *link->inertial;
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Eigen::Matrix3d R_in = R * toRotation(in.origin.rotation);
      mass_[body].add(in.mass, p + R * toVector(in.origin.position), R_in * I * R_in.transpose());
    }
    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::sort(children.begin(), children.end(), [&](const auto& a, const auto& b) {
      return xmlidx_.joint_order.at(a->name) < xmlidx_.joint_order.at(b->name);
    });
    for (const auto& j : children) {
      const urdf::LinkConstSharedPtr child = urdf_->getLink(j->child_link_name);
      const Eigen::Matrix3d R_j = R * toRotation(j->parent_to_joint_origin_transform.rotation);
      const Eigen::Vector3d p_j = p + R * toVector(j->parent_to_joint_origin_transform.position);
      if (j->type == urdf::Joint::FIXED) {
        walk(child, body, R_j, p_j);
        continue;
      }
      const int b = newBody(child->name, j->name, body);
      Body& nb = model_.bodies_[b];
      nb.R_parent_joint = R_j;
      nb.p_parent_joint = p_j;
      nb.axis = toVector(j->axis).normalized();
      nb.joint_type =
          j->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
      if (j->mimic) {
        mimics_.push_back({b, j});
      } else {
        const int ji = joint_index_.at(j->name);
        nb.joint = ji;
        model_.joints_[ji].body = b;
      }
      walk(child, b, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
    }
  }

  int newBody(const std::string& link, const std::string& joint, int parent) {
    Body b;
    b.name = link;
    b.joint_name = joint;
    b.parent = parent;
    model_.bodies_.push_back(b);
    mass_.emplace_back();
    return static_cast<int>(model_.bodies_.size()) - 1;
  }

  void finishBodies() {
    double total = 0.0;
    for (size_t i = 0; i < model_.bodies_.size(); ++i) {
      Body& b = model_.bodies_[i];
      const MassAccumulator& acc = mass_[i];
      b.mass = acc.m;
      if (acc.m > 0.0) {
        b.com = acc.first / acc.m;
        b.inertia_com = acc.I_origin - acc.m * (b.com.squaredNorm() * Eigen::Matrix3d::Identity() -
                                                b.com * b.com.transpose());
      }
      total += acc.m;
      if (b.parent >= 0) {
        b.support = model_.bodies_[b.parent].support;
        b.support.push_back(static_cast<int>(i));
      }
    }
    model_.total_mass_ = total;
    if (!(total > 0.0)) throwModelError(src_, 0, "<robot>", "expected at least one link with mass");
  }

  void resolveMimics() {
    for (const auto& [b, j] : mimics_) {
      const std::string el = "joint '" + j->name + "' <mimic>";
      auto it = joint_index_.find(j->mimic->joint_name);
      if (it == joint_index_.end()) {
        const auto master = urdf_->getJoint(j->mimic->joint_name);
        throwModelError(
            src_, jointLine(j->name), el,
            master
                ? "expected a movable, non-mimic master joint, got '" + j->mimic->joint_name + "'"
                : "expected an existing master joint, got '" + j->mimic->joint_name + "'");
      }
      Body& body = model_.bodies_[b];
      body.joint = it->second;
      body.scale = j->mimic->multiplier;
      body.offset = j->mimic->offset;
    }
    for (Body& b : model_.bodies_) {
      if (b.parent < 0) continue;
      b.q_index = model_.joints_[b.joint].q_index;
      b.u_index = model_.joints_[b.joint].u_index;
    }
  }

  /// Leg l: the subtree below the base that holds the frame `<leg>_WHEEL_CENTER`; its joints
  /// belong to the leg. Its wheel is the one body of that subtree whose link's collision shape is
  /// a cylinder, whose radius is the rolling radius.
  void findLegs() {
    for (int l = 0; l < kLegs; ++l) {
      const std::string centre = std::string(kLegNames[l]) + "_WHEEL_CENTER";
      if (!model_.hasFrame(centre)) {
        if (l > 0) throwModelError(src_, 0, centre, "expected a frame (the other legs have one)");
        return;
      }
      const Body& at = model_.bodies_[model_.frames_[model_.frameId(centre)].body];
      if (at.support.empty())
        throwModelError(src_, 0, centre, "expected a frame on a leg, not on the base");
      const int root = at.support.front();
      const urdf::Cylinder* wheel = nullptr;
      std::string wheel_link;
      for (const Body& b : model_.bodies_) {
        if (b.support.empty() || b.support.front() != root) continue;
        if (b.joint >= 0) model_.joints_[b.joint].leg = l;
        const auto link = urdf_->getLink(b.name);
        const auto* cylinder =
            link && link->collision && link->collision->geometry
                ? dynamic_cast<const urdf::Cylinder*>(link->collision->geometry.get())
                : nullptr;
        if (!cylinder) continue;
        if (wheel)
          throwModelError(src_, 0, "link '" + b.name + "' <collision>",
                          "expected one wheel cylinder on leg " + std::string(kLegNames[l]) +
                              ", '" + wheel_link + "' has one too");
        wheel = cylinder;
        wheel_link = b.name;
      }
      if (!wheel || !(wheel->radius > 0.0))
        throwModelError(src_, 0, wheel ? "link '" + wheel_link + "' <collision>" : centre,
                        "expected the leg's wheel: a collision cylinder with a positive radius");
      model_.wheel_radius_.push_back(wheel->radius);
    }
  }

  static bool close(double a, double b) {
    if (std::isinf(a) || std::isinf(b)) return a == b;
    return std::abs(a - b) <= 1e-9 * std::max(1.0, std::max(std::abs(a), std::abs(b)));
  }

  void applyUrdfLimits() {
    for (Joint& j : model_.joints_) {
      const auto& uj = urdf_->joints_.at(j.name);
      if (j.continuous || !uj->limits) {
        j.limits.lower = -std::numeric_limits<double>::infinity();
        j.limits.upper = std::numeric_limits<double>::infinity();
      } else {
        j.limits.lower = uj->limits->lower;
        j.limits.upper = uj->limits->upper;
      }
      if (uj->limits) {
        j.limits.velocity = uj->limits->velocity;
        j.limits.effort = uj->limits->effort;
      }
    }
  }

  void applyMachine() {
    const std::string& ysrc = machine_->source;
    for (const auto& [name, ja] : machine_->joints) {
      if (joint_index_.count(ja.name)) continue;
      const auto uj = urdf_->getJoint(ja.name);
      throwModelError(ysrc, ja.line, "joints." + ja.name,
                      uj ? "expected an independent joint of " + src_ +
                               " (this one is fixed or a mimic, so it has no coordinate)"
                         : "expected a joint of " + src_ + "; the URDF has no joint of that name");
    }
    for (Joint& j : model_.joints_) {
      const JointActuation* ja = machine_->find(j.name);
      if (!ja)
        throwModelError(ysrc, 0, "joints",
                        "expected an entry for joint '" + j.name + "' of " + src_);
      j.mode = ja->mode;
      j.has_encoder = ja->encoder;
      j.limits = ja->limits.limits();
      const auto& uj = urdf_->joints_.at(j.name);
      const std::string el = "joint '" + j.name + "' <limit>";
      if (j.continuous == ja->limits.hasPosition())
        throwModelError(ysrc, ja->line, "joints." + j.name + ".limits",
                        j.continuous ? "expected no lower/upper: the URDF joint is continuous"
                                     : "expected lower and upper: the URDF joint is bounded");
      if (!uj->limits) throwModelError(src_, jointLine(j.name), el, "expected a <limit> element");
      const auto check = [&](const char* field, double urdf_v, double yaml_v) {
        if (!close(urdf_v, yaml_v))
          throwModelError(src_, jointLine(j.name), el + " " + field,
                          "expected " + std::to_string(yaml_v) + " as in " + ysrc + ":" +
                              std::to_string(ja->line) + ", got " + std::to_string(urdf_v));
      };
      if (!j.continuous) {
        check("lower", uj->limits->lower, *ja->limits.lower);
        check("upper", uj->limits->upper, *ja->limits.upper);
      }
      check("velocity", uj->limits->velocity, ja->limits.velocity);
      check("effort", uj->limits->effort, ja->limits.effort);
    }
  }

  void buildNominal() {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model_.nq_);
    q[6] = 1.0;  // identity quaternion (x y z w)
    if (machine_) {
      for (const auto& [name, value] : machine_->nominal_posture) {
        auto it = joint_index_.find(name);
        if (it == joint_index_.end())
          throwModelError(machine_->source, 0, "nominal_posture." + name,
                          "expected an independent joint of " + src_);
        q[model_.joints_[it->second].q_index] = value;
      }
    }
    model_.q_nominal_ = q;
  }

  const std::string& xml_;
  std::string src_;
  const MachineConfig* machine_;
  XmlIndex xmlidx_;
  urdf::ModelInterfaceSharedPtr urdf_;
  Model model_;
  std::vector<MassAccumulator> mass_;
  std::unordered_map<std::string, int> joint_index_;
  std::vector<std::pair<int, urdf::JointSharedPtr>> mimics_;
};

Model buildModel(const std::string& urdf_xml, const std::string& urdf_source,
                 const MachineConfig* machine) {
  return ModelBuilder(urdf_xml, urdf_source, machine).build();
}

Model loadModel(const std::string& urdf_path, const std::string& machine_path) {
  return loadModel(urdf_path, loadMachineConfig(machine_path));
}

Model loadModel(const std::string& urdf_path, const MachineConfig& machine) {
  return buildModel(readFile(urdf_path), urdf_path, &machine);
}

/// WALKEX_ASSETS, else beside the binary: <prefix>/bin/walkex finds <prefix>/share/walkex/assets,
/// as `cmake --install` lays them out and as the build tree does (share/walkex/assets there is a
/// link to the sources' assets/, next to harness/, tests/ and bench/). No path is baked in.
static std::string assetsDir() {
  if (const char* env = std::getenv("WALKEX_ASSETS"); env && *env) return env;
  static const std::string beside = [] {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::filesystem::path dir = exe.parent_path().parent_path() / "share/walkex/assets";
    if (ec || !std::filesystem::is_directory(dir))
      throw std::runtime_error("no assets: WALKEX_ASSETS is not set and " + dir.string() +
                               " is not a folder (`cmake --install` puts them there)");
    return dir.string();
  }();
  return beside;
}

std::string assetPath(const std::string& relative) { return assetsDir() + "/" + relative; }
std::string defaultUrdfPath() { return assetPath("heap/heap.urdf"); }
std::string defaultMachinePath() { return assetPath("heap/machine.yaml"); }

}  // namespace walkex::model
