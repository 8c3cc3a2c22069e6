#include "walkex/harness/model_info.hpp"

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "walkex/model/center_of_mass.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"

namespace walkex::harness {
namespace {

struct NominalFacts {
  Eigen::Vector3d com;
  std::vector<std::pair<std::string, Eigen::Vector3d>> wheels;
};

/// CoM and wheel centres at the nominal posture; the base sits at the origin, so I = BASE.
NominalFacts nominalFacts(const model::Model& model) {
  model::Data data(model);
  model::forwardKinematics(model, data, model.nominalConfiguration());
  model::centerOfMass(model, data);
  NominalFacts facts{data.com, {}};
  for (const auto& f : model.frames()) {
    if (f.name.size() > 13 && f.name.ends_with("_WHEEL_CENTER"))
      facts.wheels.emplace_back(f.name, data.p_frame[model.frameId(f.name)]);
  }
  return facts;
}

const char* typeName(const model::Joint& j) {
  if (j.type == model::JointType::kPrismatic) return "prismatic";
  return j.continuous ? "continuous" : "revolute";
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string modelInfoJson(const model::Model& model) {
  const NominalFacts facts = nominalFacts(model);
  nlohmann::json j;
  j["name"] = model.name();
  j["n_q"] = model.nq();
  j["n_u"] = model.nu();
  j["n_joints"] = model.nJoints();
  j["total_mass_kg"] = model.totalMass();
  j["com_nominal"] = vec(facts.com);
  j["wheel_centers_nominal"] = nlohmann::json::object();
  for (const auto& [name, p] : facts.wheels) j["wheel_centers_nominal"][name] = vec(p);
  j["joints"] = nlohmann::json::array();
  for (const auto& jt : model.joints()) {
    nlohmann::json e;
    e["name"] = jt.name;
    e["type"] = typeName(jt);
    e["mode"] = model::toString(jt.mode);
    e["encoder"] = jt.has_encoder;
    e["lower"] = jt.continuous ? nlohmann::json(nullptr) : nlohmann::json(jt.limits.lower);
    e["upper"] = jt.continuous ? nlohmann::json(nullptr) : nlohmann::json(jt.limits.upper);
    e["velocity"] = jt.limits.velocity;
    e["effort"] = jt.limits.effort;
    j["joints"].push_back(e);
  }
  return j.dump(2) + "\n";
}

std::string modelInfoText(const model::Model& model) {
  const NominalFacts facts = nominalFacts(model);
  std::ostringstream os;
  char line[256];
  os << "model '" << model.name() << "' from " << model.source() << "\n";
  std::snprintf(line, sizeof line, "  n_q %d, n_u %d, independent joints %d, total mass %.1f kg\n",
                model.nq(), model.nu(), model.nJoints(), model.totalMass());
  os << line;
  std::snprintf(line, sizeof line, "  CoM at nominal posture (BASE): [%.3f, %.3f, %.3f] m\n",
                facts.com.x(), facts.com.y(), facts.com.z());
  os << line << "  wheel centres at nominal posture (BASE):\n";
  for (const auto& [name, p] : facts.wheels) {
    std::snprintf(line, sizeof line, "    %-16s [%7.3f, %7.3f, %7.3f] m\n", name.c_str(), p.x(),
                  p.y(), p.z());
    os << line;
  }
  std::snprintf(line, sizeof line, "  %-10s %-10s %-8s %-7s %10s %10s %9s %10s\n", "joint", "type",
                "mode", "encoder", "lower", "upper", "velocity", "effort");
  os << line;
  for (const auto& jt : model.joints()) {
    char lo[32], hi[32];
    if (jt.continuous) {
      std::snprintf(lo, sizeof lo, "-");
      std::snprintf(hi, sizeof hi, "-");
    } else {
      std::snprintf(lo, sizeof lo, "%.4f", jt.limits.lower);
      std::snprintf(hi, sizeof hi, "%.4f", jt.limits.upper);
    }
    std::snprintf(line, sizeof line, "  %-10s %-10s %-8s %-7s %10s %10s %9.3f %10.0f\n",
                  jt.name.c_str(), typeName(jt), model::toString(jt.mode),
                  jt.has_encoder ? "yes" : "no", lo, hi, jt.limits.velocity, jt.limits.effort);
    os << line;
  }
  os << "  (lower/upper in rad or m; velocity in rad/s or m/s; effort in N·m or N)\n";
  return os.str();
}

}  // namespace walkex::harness
