#include "walkex/model/machine_config.hpp"

#include <cmath>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "walkex/model/detail/yaml_read.hpp"
#include "walkex/model/errors.hpp"

namespace walkex::model {
namespace {

using yaml::lineOf;
using yaml::readNumber;

JointLimits readLimits(const YAML::Node& n, const std::string& src, const std::string& joint,
                       bool& has_position) {
  const std::string el = "joints." + joint + ".limits";
  if (!n || !n.IsMap())
    throwModelError(src, lineOf(n), el, "expected a map {lower, upper, velocity, effort}");
  JointLimits lim;
  has_position = static_cast<bool>(n["lower"]) || static_cast<bool>(n["upper"]);
  if (has_position) {
    if (!n["lower"] || !n["upper"])
      throwModelError(src, lineOf(n), el,
                      "expected both 'lower' and 'upper' (or neither, for a continuous joint)");
    lim.lower = readNumber(n["lower"], src, el + ".lower");
    lim.upper = readNumber(n["upper"], src, el + ".upper");
    if (!(lim.lower <= lim.upper)) throwModelError(src, lineOf(n), el, "expected lower <= upper");
  } else {
    lim.lower = -std::numeric_limits<double>::infinity();
    lim.upper = std::numeric_limits<double>::infinity();
  }
  lim.velocity = readNumber(n["velocity"], src, el + ".velocity");
  lim.effort = readNumber(n["effort"], src, el + ".effort");
  if (!(lim.velocity > 0))
    throwModelError(src, lineOf(n["velocity"]), el + ".velocity", "expected a positive number");
  if (!(lim.effort > 0))
    throwModelError(src, lineOf(n["effort"]), el + ".effort", "expected a positive number");
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (key != "lower" && key != "upper" && key != "velocity" && key != "effort")
      throwModelError(src, lineOf(kv.first), el + "." + key,
                      "unknown key (expected lower, upper, velocity, effort)");
  }
  return lim;
}

}  // namespace

const char* toString(ActuationMode mode) {
  return mode == ActuationMode::kTorque ? "torque" : "velocity";
}

const JointActuation* MachineConfig::find(const std::string& joint) const {
  for (const auto& j : joints)
    if (j.name == joint) return &j;
  return nullptr;
}

MachineConfig parseMachineConfig(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = yaml::loadDocument(yaml_text, source);
  MachineConfig cfg;
  cfg.source = source;
  if (!root.IsMap()) throwModelError(source, 0, "document", "expected a map with 'joints'");
  const YAML::Node joints = root["joints"];
  if (!joints || !joints.IsMap())
    throwModelError(source, lineOf(root), "joints", "expected a map of joint name → entry");
  for (const auto& kv : joints) {
    JointActuation ja;
    ja.name = kv.first.as<std::string>();
    ja.line = lineOf(kv.first);
    const YAML::Node& e = kv.second;
    const std::string el = "joints." + ja.name;
    if (!e.IsMap())
      throwModelError(source, ja.line, el, "expected a map with mode, encoder, limits");
    if (cfg.find(ja.name)) throwModelError(source, ja.line, el, "joint listed twice");
    const YAML::Node mode = e["mode"];
    if (!mode)
      throwModelError(source, ja.line, el + ".mode", "missing (expected 'torque' or 'velocity')");
    const std::string m = mode.Scalar();
    if (m == "torque") {
      ja.mode = ActuationMode::kTorque;
    } else if (m == "velocity") {
      ja.mode = ActuationMode::kVelocity;
    } else {
      throwModelError(source, lineOf(mode), el + ".mode",
                      "expected 'torque' or 'velocity', got '" + m + "'");
    }
    if (!e["encoder"])
      throwModelError(source, ja.line, el + ".encoder", "missing (expected true or false)");
    ja.has_encoder = yaml::readBool(e["encoder"], source, el + ".encoder");
    ja.limits = readLimits(e["limits"], source, ja.name, ja.has_position_limits);
    if (const YAML::Node hyd = e["hydraulics"]) {
      if (!hyd.IsMap())
        throwModelError(source, lineOf(hyd), el + ".hydraulics", "expected a map of name → number");
      // yaml-cpp 0.7 does not resolve merge keys: a "<<" entry's map is taken first and the
      // entry's own keys override it, as YAML 1.1 specifies.
      if (const YAML::Node base = hyd["<<"]) {
        if (!base.IsMap())
          throwModelError(source, lineOf(base), el + ".hydraulics.<<",
                          "expected an alias of a map");
        for (const auto& p : base) {
          const auto key = p.first.as<std::string>();
          ja.hydraulics[key] = readNumber(p.second, source, el + ".hydraulics." + key);
        }
      }
      for (const auto& p : hyd) {
        const auto key = p.first.as<std::string>();
        if (key == "<<") continue;
        ja.hydraulics[key] = readNumber(p.second, source, el + ".hydraulics." + key);
      }
    }
    cfg.joints.push_back(std::move(ja));
  }
  if (const YAML::Node nom = root["nominal_posture"]) {
    cfg.nominal_line = lineOf(nom);
    if (!nom.IsMap())
      throwModelError(source, cfg.nominal_line, "nominal_posture",
                      "expected a map of joint name → position");
    for (const auto& kv : nom) {
      const auto name = kv.first.as<std::string>();
      if (!cfg.find(name))
        throwModelError(source, lineOf(kv.first), "nominal_posture." + name,
                        "expected a joint listed under 'joints'");
      cfg.nominal[name] = readNumber(kv.second, source, "nominal_posture." + name);
    }
  }
  return cfg;
}

MachineConfig loadMachineConfig(const std::string& path) {
  return parseMachineConfig(yaml::readFileText(path), path);
}

}  // namespace walkex::model
