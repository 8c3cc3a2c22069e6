#include "walkex/twin/twin_machine.hpp"

#include <stdexcept>

#include "walkex/model/center_of_mass.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"

namespace walkex::twin {
namespace {

/// |r|² I − r rᵀ: a point mass's inertia about a point r away from it, per kg.
Eigen::Matrix3d pointInertia(const Eigen::Vector3d& r) {
  return r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
}

/// Another description in place of the nominal one: same joints, in the same order, of the same
/// type and actuation (what the controller's commands and the sensors' channels are indexed by).
void checkSameJoints(const model::Model& nominal, const model::Model& other,
                     const std::string& source, int line) {
  const auto fail = [&](const std::string& what) {
    throw ConfigError(source, line, "twin.urdf",
                      "expected a description with the nominal machine's joints: " + what);
  };
  if (other.nJoints() != nominal.nJoints())
    fail(other.source() + " has " + std::to_string(other.nJoints()) + " joints, the nominal " +
         std::to_string(nominal.nJoints()));
  for (const model::Joint& j : nominal.joints()) {
    const model::Joint& o = other.joint(j.index);
    if (o.name != j.name)
      fail("joint " + std::to_string(j.index) + " is " + o.name + ", not " + j.name);
    if (o.type != j.type || o.mode != j.mode || o.has_encoder != j.has_encoder)
      fail(j.name + " differs in type, actuation or encoder");
  }
}

/// The joints a twin.actuators key names.
std::vector<int> jointsNamed(const model::Model& m, const std::string& key,
                             const std::string& source, int line) {
  std::vector<int> out;
  if (m.hasJoint(key)) return {m.jointId(key)};
  for (const model::Joint& j : m.joints()) {
    bool in = key == "all" || (key == "legs" && j.leg >= 0) || (key == "arm" && j.leg < 0);
    if (key == "wheels")
      for (const char* leg : model::kLegNames) in = in || j.name == std::string(leg) + "_WHEEL";
    for (int l = 0; l < model::kLegs; ++l) in = in || (key == model::kLegNames[l] && j.leg == l);
    if (in) out.push_back(j.index);
  }
  if (out.empty())
    throw ConfigError(source, line, "twin.actuators." + key,
                      "expected a joint, a leg (LF, RF, LH, RH), legs, wheels, arm or all");
  return out;
}

std::vector<model::BodyInertial> variedInertials(const model::Model& m, const TwinVariation& v,
                                                 const std::string& source) {
  std::vector<model::BodyInertial> out;
  for (const model::Body& b : m.bodies()) out.push_back({b.mass, b.com, b.inertia_com});
  for (const auto& [name, lv] : v.links) {
    const std::string field = "twin.links." + name;
    if (!m.hasFrame(name))
      throw ConfigError(source, lv.line, field, "expected a link of " + m.source());
    const int body = m.frame(m.frameId(name)).body;
    if (m.body(body).name != name)
      throw ConfigError(source, lv.line, field,
                        "a fixed link, merged into body '" + m.body(body).name + "': name that");
    if (m.body(body).mass <= 0.0)
      throw ConfigError(source, lv.line, field, "a link without mass: nothing to vary");
    model::BodyInertial& bi = out[body];
    bi.mass *= lv.mass_scale;
    bi.com += lv.com_offset_m;
    bi.inertia_com *= lv.inertia_scale.value_or(lv.mass_scale);
  }
  if (v.payload.mass_kg > 0.0) {
    const model::Frame& f = m.frame(m.frameId("SHOVEL"));
    model::BodyInertial& bi = out[f.body];
    const Eigen::Vector3d p = f.p_body_frame + f.R_body_frame * v.payload.offset_m;
    const double mp = v.payload.mass_kg, total = bi.mass + mp;
    const Eigen::Vector3d com = (bi.mass * bi.com + mp * p) / total;
    bi.inertia_com += bi.mass * pointInertia(bi.com - com) + mp * pointInertia(p - com);
    bi.com = com;
    bi.mass = total;
  }
  return out;
}

model::SensorConfig scaledSensors(model::SensorConfig s, const SensorVariation& v) {
  const double n = v.noise_scale, b = v.bias_scale;
  s.joints.encoder_noise *= n;
  s.joints.encoder_velocity_noise *= n;
  s.joints.effort_noise *= n;
  for (model::ImuConfig* imu : {&s.imus.chassis, &s.imus.cabin}) {
    imu->gyro_noise *= n;
    imu->accelerometer_noise *= n;
    imu->gyro_bias *= b;
    imu->accelerometer_bias *= b;
  }
  s.gnss.noise_m *= n;
  return s;
}

}  // namespace

TwinMachine buildTwinMachine(const model::Model& nominal, const model::MachineConfig& machine,
                             const model::SensorConfig& sensors, const TwinVariation& v,
                             const std::string& source) {
  const bool other = !v.urdf_path.empty() || !v.machine_path.empty();
  model::MachineConfig twin_machine =
      v.machine_path.empty() ? machine : model::loadMachineConfig(v.machine_path);
  model::Model base =
      other ? model::loadModel(v.urdf_path.empty() ? nominal.source() : v.urdf_path, twin_machine)
            : nominal;
  if (other) checkSameJoints(nominal, base, source, v.line);

  std::vector<double> radii;
  for (int l = 0; l < model::kLegs; ++l) {
    const auto at = [&](const char* key) {
      const auto it = v.wheel_radius_error_m.find(key);
      return it == v.wheel_radius_error_m.end() ? 0.0 : it->second;
    };
    radii.push_back(base.wheelRadius(l) + at("all") + at(model::kLegNames[l]));
  }
  TwinMachine out{std::move(twin_machine), base, scaledSensors(sensors, v.sensors), {}};
  if (!v.links.empty() || v.payload.mass_kg > 0.0 || !v.wheel_radius_error_m.empty()) {
    try {
      out.model = base.withPhysicalParameters(variedInertials(base, v, source), radii);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(source, v.line, "twin", e.what());
    }
  }
  if (!v.actuators.empty()) {
    out.actuators.assign(base.nJoints(), ActuatorVariation{});
    for (const auto& [key, av] : v.actuators) {
      for (int j : jointsNamed(base, key, source, av.line)) {
        out.actuators[j] = av;
        // Refused here, where the joint's own parameters are known, not in the twin's constructor.
        const model::JointActuation* a = out.machine.find(base.joint(j).name);
        try {
          if (a && base.joint(j).mode == model::ActuationMode::kTorque)
            varied(torqueActuatorParams(*a, out.machine.source), av);
          else if (a)
            varied(velocityActuatorParams(*a, out.machine.source), av);
        } catch (const std::invalid_argument& e) {
          throw ConfigError(source, av.line, "twin.actuators." + key,
                            base.joint(j).name + ": " + e.what());
        }
      }
    }
  }
  return out;
}

MassSummary massSummary(const model::Model& model) {
  model::Data data(model);
  model::forwardKinematics(model, data, model.nominalConfiguration());
  model::centerOfMass(model, data);
  return {model.totalMass(), data.com};
}

}  // namespace walkex::twin
