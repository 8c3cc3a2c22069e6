#include "walkex/control/controller_config.hpp"

#include <algorithm>

#include "walkex/model/detail/yaml_read.hpp"
#include "walkex/model/errors.hpp"
#include "walkex/model/load.hpp"

namespace walkex::control {
namespace {

namespace yaml = model::yaml;

struct Reader {
  const std::string& src;
  YAML::Node map(const YAML::Node& parent, const char* key, const std::string& el) const {
    return yaml::requireMap(parent, key, src, el);
  }
  double number(const YAML::Node& parent, const char* key, const std::string& el, double lo,
                double hi) const {
    return yaml::readNumberIn(parent[key], src, el + "." + key, lo, hi);
  }
  TaskGain gain(const YAML::Node& parent, const char* key, const std::string& el) const {
    const std::string e = el + "." + key;
    const YAML::Node n = map(parent, key, e);
    yaml::onlyKeys(n, src, e, {"omega", "zeta", "integral"});
    TaskGain g{number(n, "omega", e, 0.0, 100.0), number(n, "zeta", e, 0.0, 10.0)};
    if (n["integral"]) g.integral = number(n, "integral", e, 0.0, 100.0);
    return g;
  }
  /// A map from joint-name suffix to a number in [lo, hi], in the file's order.
  std::vector<std::pair<std::string, double>> perSuffix(const YAML::Node& parent, const char* key,
                                                        const std::string& el, double lo,
                                                        double hi) const {
    const std::string e = el + "." + key;
    std::vector<std::pair<std::string, double>> out;
    for (const auto& kv : map(parent, key, e)) {
      const std::string suffix = kv.first.as<std::string>();
      out.emplace_back(suffix, yaml::readNumberIn(kv.second, src, e + "." + suffix, lo, hi));
    }
    return out;
  }
  int level(const YAML::Node& parent, const char* key) const {
    const double v = number(parent, key, "priorities", 1, 10);
    if (v != static_cast<int>(v))
      model::throwModelError(src, yaml::lineOf(parent[key]), std::string("priorities.") + key,
                             "expected an integer level");
    return static_cast<int>(v);
  }
};

}  // namespace

int ControllerConfig::Priorities::deepest() const {
  return std::max(
      {physics, base_roll_pitch_height, base_yaw_xy, wheel_yaw, wheel_xy, swing, regularization});
}

ControllerConfig parseControllerConfig(const std::string& text, const std::string& src) {
  const YAML::Node root = yaml::loadDocument(text, src);
  if (!root.IsMap()) model::throwModelError(src, 0, "document", "expected a map");
  yaml::onlyKeys(root, src, "",
                 {"priorities", "base", "wheels", "shovel", "contact", "limits", "regularization",
                  "impedance", "friction_feedforward", "flow_compensation", "ik", "wheel_speed",
                  "reference_pace", "joint_pd"});
  const Reader r{src};
  ControllerConfig c;
  c.source = src;
  const YAML::Node p = r.map(root, "priorities", "priorities");
  yaml::onlyKeys(p, src, "priorities",
                 {"physics", "base_roll_pitch_height", "base_yaw_xy", "wheel_yaw", "wheel_xy",
                  "swing", "regularization"});
  c.priorities.physics = r.level(p, "physics");
  c.priorities.base_roll_pitch_height = r.level(p, "base_roll_pitch_height");
  c.priorities.base_yaw_xy = r.level(p, "base_yaw_xy");
  c.priorities.wheel_yaw = r.level(p, "wheel_yaw");
  c.priorities.wheel_xy = r.level(p, "wheel_xy");
  c.priorities.swing = r.level(p, "swing");
  c.priorities.regularization = r.level(p, "regularization");
  if (c.priorities.physics != 1)
    model::throwModelError(
        src, yaml::lineOf(p["physics"]), "priorities.physics",
        "expected 1: the equations of motion, contacts and limits must stay on top");

  const YAML::Node b = r.map(root, "base", "base");
  yaml::onlyKeys(b, src, "base", {"roll_pitch", "height", "xy", "yaw", "min_clearance_m"});
  if (b["min_clearance_m"])
    c.base_min_clearance = r.number(b, "min_clearance_m", "base", 0.0, 10.0);
  c.base_roll_pitch = r.gain(b, "roll_pitch", "base");
  c.base_height = r.gain(b, "height", "base");
  c.base_xy = r.gain(b, "xy", "base");
  c.base_yaw = r.gain(b, "yaw", "base");
  const YAML::Node w = r.map(root, "wheels", "wheels");
  yaml::onlyKeys(w, src, "wheels", {"xy", "yaw", "normal_damping", "pursuit"});
  c.wheel_xy = r.gain(w, "xy", "wheels");
  c.wheel_yaw = r.gain(w, "yaw", "wheels");
  c.wheel_normal_damping = r.number(w, "normal_damping", "wheels", 0.0, 1000.0);
  const YAML::Node pu = r.map(w, "pursuit", "wheels.pursuit");
  yaml::onlyKeys(pu, src, "wheels.pursuit", {"gain", "full_speed"});
  c.wheel_pursuit_gain = r.number(pu, "gain", "wheels.pursuit", 0.0, 1000.0);
  c.wheel_pursuit_full_speed = r.number(pu, "full_speed", "wheels.pursuit", 1e-3, 100.0);
  const YAML::Node s = r.map(root, "shovel", "shovel");
  yaml::onlyKeys(s, src, "shovel", {"position", "orientation"});
  c.shovel_position = r.gain(s, "position", "shovel");
  c.shovel_orientation = r.gain(s, "orientation", "shovel");
  const YAML::Node ct = r.map(root, "contact", "contact");
  yaml::onlyKeys(ct, src, "contact", {"friction_coefficient", "min_normal_force"});
  c.friction_coefficient = r.number(ct, "friction_coefficient", "contact", 0.01, 2.0);
  c.min_normal_force = r.number(ct, "min_normal_force", "contact", 0.0, 1e6);
  const YAML::Node l = r.map(root, "limits", "limits");
  yaml::onlyKeys(l, src, "limits", {"horizon_s"});
  c.limit_horizon_s = r.number(l, "horizon_s", "limits", 0.001, 10.0);
  const YAML::Node rg = r.map(root, "regularization", "regularization");
  yaml::onlyKeys(rg, src, "regularization", {"acceleration_weight", "force_weight"});
  c.acceleration_weight = r.number(rg, "acceleration_weight", "regularization", 1e-9, 1e9);
  c.force_weight = r.number(rg, "force_weight", "regularization", 1e-12, 1e9);
  const YAML::Node imp = r.map(root, "impedance", "impedance");
  yaml::onlyKeys(imp, src, "impedance",
                 {"omega", "zeta", "stiffness_per_effort", "damping_time_s"});
  c.impedance = {r.number(imp, "omega", "impedance", 0.0, 100.0),
                 r.number(imp, "zeta", "impedance", 0.0, 10.0)};
  c.impedance_damping_time = r.number(imp, "damping_time_s", "impedance", 0.0, 10.0);
  c.impedance_floors = r.perSuffix(imp, "stiffness_per_effort", "impedance", 0.0, 1000.0);
  const YAML::Node ff = r.map(root, "friction_feedforward", "friction_feedforward");
  yaml::onlyKeys(ff, src, "friction_feedforward", {"legs", "arm", "velocity", "viscous"});
  c.friction_leg = r.number(ff, "legs", "friction_feedforward", 0.0, 1e6);
  c.friction_arm = r.number(ff, "arm", "friction_feedforward", 0.0, 1e6);
  c.friction_velocity = r.number(ff, "velocity", "friction_feedforward", 1e-6, 10.0);
  if (ff["viscous"])
    c.viscous_friction = r.perSuffix(ff, "viscous", "friction_feedforward", 0.0, 1e7);
  if (root["flow_compensation"]) {
    const YAML::Node fc = r.map(root, "flow_compensation", "flow_compensation");
    yaml::onlyKeys(fc, src, "flow_compensation", {"max_gain"});
    c.flow_max_gain = r.number(fc, "max_gain", "flow_compensation", 1.0, 100.0);
  }
  const YAML::Node ik = r.map(root, "ik", "ik");
  yaml::onlyKeys(ik, src, "ik", {"gain", "swing_steer_lever_m"});
  c.ik_gain = r.number(ik, "gain", "ik", 0.0, 100.0);
  if (ik["swing_steer_lever_m"])
    c.ik_swing_steer_lever = r.number(ik, "swing_steer_lever_m", "ik", 0.0, 100.0);
  const YAML::Node ws = r.map(root, "wheel_speed", "wheel_speed");
  yaml::onlyKeys(ws, src, "wheel_speed",
                 {"kp", "ki", "integral_limit", "dead_band", "dead_band_width", "slip_freeze_mps"});
  c.wheel_kp = r.number(ws, "kp", "wheel_speed", 0.0, 100.0);
  c.wheel_ki = r.number(ws, "ki", "wheel_speed", 0.0, 100.0);
  c.wheel_integral_limit = r.number(ws, "integral_limit", "wheel_speed", 0.0, 100.0);
  if (ws["dead_band"]) c.wheel_dead_band = r.number(ws, "dead_band", "wheel_speed", 0.0, 0.5);
  if (ws["dead_band_width"])
    c.wheel_dead_band_width = r.number(ws, "dead_band_width", "wheel_speed", 1e-4, 10.0);
  if (ws["slip_freeze_mps"])
    c.wheel_slip_freeze = r.number(ws, "slip_freeze_mps", "wheel_speed", 0.0, 10.0);
  if (root["reference_pace"]) {  // absent: the plan's own clock
    const YAML::Node rp = r.map(root, "reference_pace", "reference_pace");
    yaml::onlyKeys(
        rp, src, "reference_pace",
        {"enabled", "error_start_m", "error_span_m", "min_pace", "pace_rate", "direction_speed_mps",
         "stall_speed_mps", "patience_s", "limb_lever_m", "across_from_m"});
    c.pace.enabled = yaml::readBool(rp["enabled"], src, "reference_pace.enabled");
    c.pace.error_start_m = r.number(rp, "error_start_m", "reference_pace", 0.0, 10.0);
    c.pace.error_span_m = r.number(rp, "error_span_m", "reference_pace", 1e-3, 10.0);
    c.pace.min_pace = r.number(rp, "min_pace", "reference_pace", 0.01, 1.0);
    c.pace.pace_rate = r.number(rp, "pace_rate", "reference_pace", 0.01, 1000.0);
    c.pace.direction_speed_mps = r.number(rp, "direction_speed_mps", "reference_pace", 1e-3, 10.0);
    c.pace.stall_speed_mps = r.number(rp, "stall_speed_mps", "reference_pace", 0.0, 10.0);
    c.pace.patience_s = r.number(rp, "patience_s", "reference_pace", 0.0, 1e4);
    if (rp["limb_lever_m"])
      c.pace.limb_lever_m = r.number(rp, "limb_lever_m", "reference_pace", 0.0, 100.0);
    if (rp["across_from_m"])
      c.pace.across_from_m = r.number(rp, "across_from_m", "reference_pace", 0.0, 10.0);
  }
  const YAML::Node jp = r.map(root, "joint_pd", "joint_pd");
  yaml::onlyKeys(jp, src, "joint_pd", {"omega", "zeta", "integral_omega"});
  c.joint_pd = {r.number(jp, "omega", "joint_pd", 0.0, 100.0),
                r.number(jp, "zeta", "joint_pd", 0.0, 10.0)};
  c.joint_pd_integral_omega = r.number(jp, "integral_omega", "joint_pd", 0.0, 100.0);
  return c;
}

ControllerConfig loadControllerConfig(const std::string& path) {
  return parseControllerConfig(yaml::readFileText(path), path);
}

std::string defaultControllerPath() { return model::assetPath("heap/controller.yaml"); }

}  // namespace walkex::control
