#include <cmath>
#include <map>
#include <vector>

#include "walkex/model/detail/yaml_read.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/planner.hpp"

namespace walkex::plan {

PlannerConfig parsePlannerConfig(const std::string& text, const std::string& src) {
  namespace yaml = model::yaml;
  const YAML::Node root = yaml::loadDocument(text, src);
  if (!root.IsMap())
    model::throwModelError(src, 0, "document",
                           "expected a map with transcription, limits, weights, ipopt");
  yaml::onlyKeys(root, src, "", {"transcription", "limits", "weights", "ipopt"});
  PlannerConfig c;
  c.source = src;
  const YAML::Node t = yaml::requireMap(root, "transcription", src, "transcription");
  yaml::onlyKeys(
      t, src, "transcription",
      {"intervals_per_s", "points_per_interval", "drive_speed_mps", "min_duration_s",
       "joint_limit_rows_at_nodes", "first_guess_qp_steps", "first_guess_qp_multipliers"});
  c.intervals_per_s =
      yaml::readNumberIn(t["intervals_per_s"], src, "transcription.intervals_per_s", 0.1, 100.0);
  const auto wholeNumberIn = [&](const YAML::Node& n, const std::string& el, double lo, double hi) {
    const double v = yaml::readNumberIn(n, src, el, lo, hi);
    if (v != std::floor(v))
      model::throwModelError(src, yaml::lineOf(n), el, "expected a whole number");
    return static_cast<int>(v);
  };
  // An optional {drive: …, step: …} map under t: each value given read by `read`.
  const auto perManeuver = [&](const char* key, auto& out, auto read) {
    if (!t[key]) return;
    const std::string el = std::string("transcription.") + key;
    const YAML::Node m = yaml::requireMap(t, key, src, el);
    yaml::onlyKeys(m, src, el, {"drive", "step"});
    if (m["drive"]) out.drive = read(m["drive"], el + ".drive");
    if (m["step"]) out.step = read(m["step"], el + ".step");
  };
  c.points_per_interval =
      wholeNumberIn(t["points_per_interval"], "transcription.points_per_interval", 1, 20);
  c.drive_speed =
      yaml::readNumberIn(t["drive_speed_mps"], src, "transcription.drive_speed_mps", 0.01, 10.0);
  c.min_duration =
      yaml::readNumberIn(t["min_duration_s"], src, "transcription.min_duration_s", 0.1, 1e4);
  perManeuver(
      "joint_limit_rows_at_nodes", c.joint_limit_rows_at_nodes,
      [&](const YAML::Node& n, const std::string& el) { return yaml::readBool(n, src, el); });
  perManeuver(
      "first_guess_qp_steps", c.first_guess_qp_steps,
      [&](const YAML::Node& n, const std::string& el) { return wholeNumberIn(n, el, 0, 20); });
  if (t["first_guess_qp_multipliers"]) {
    const std::string el = "transcription.first_guess_qp_multipliers";
    const YAML::Node q = yaml::requireMap(t, "first_guess_qp_multipliers", src, el);
    yaml::onlyKeys(q, src, el, {"mu", "push"});
    c.first_guess_qp_multipliers.enabled = true;
    if (q["mu"])
      c.first_guess_qp_multipliers.mu = yaml::readNumberIn(q["mu"], src, el + ".mu", 1e-14, 1e3);
    if (q["push"])
      c.first_guess_qp_multipliers.push =
          yaml::readNumberIn(q["push"], src, el + ".push", 1e-14, 0.5);
  }
  const YAML::Node l = yaml::requireMap(root, "limits", src, "limits");
  yaml::onlyKeys(l, src, "limits",
                 {"stability_margin_m", "joint_limit_margin", "base_roll_pitch_deg",
                  "base_angular_rate_dps", "shovel_speed_mps", "self_collision_min_distance_m",
                  "self_collision_constraint", "self_collision_sphere_cell_m",
                  "self_collision_softness_m", "swing_clearance_inset_s", "min_base_height_m"});
  c.joint_limit_margin =
      yaml::readNumberIn(l["joint_limit_margin"], src, "limits.joint_limit_margin", 0.0, 0.5);
  c.stability_margin =
      yaml::readNumberIn(l["stability_margin_m"], src, "limits.stability_margin_m", -10.0, 10.0);
  c.base_roll_pitch_max =
      yaml::readNumberIn(l["base_roll_pitch_deg"], src, "limits.base_roll_pitch_deg", 0.0, 90.0) *
      M_PI / 180.0;
  c.base_angular_rate_max = yaml::readNumberIn(l["base_angular_rate_dps"], src,
                                               "limits.base_angular_rate_dps", 0.0, 360.0) *
                            M_PI / 180.0;
  c.shovel_speed_max =
      yaml::readNumberIn(l["shovel_speed_mps"], src, "limits.shovel_speed_mps", 0.0, 100.0);
  if (l["min_base_height_m"])
    c.min_base_height =
        yaml::readNumberIn(l["min_base_height_m"], src, "limits.min_base_height_m", 0.0, 10.0);
  c.swing_clearance_inset = yaml::readNumberIn(l["swing_clearance_inset_s"], src,
                                               "limits.swing_clearance_inset_s", 0.0, 10.0);
  c.self_collision_min_distance = yaml::readNumberIn(
      l["self_collision_min_distance_m"], src, "limits.self_collision_min_distance_m", 0.0, 10.0);
  c.self_collision_constraint =
      yaml::readBool(l["self_collision_constraint"], src, "limits.self_collision_constraint");
  c.self_collision_cell = yaml::readNumberIn(l["self_collision_sphere_cell_m"], src,
                                             "limits.self_collision_sphere_cell_m", 0.05, 2.0);
  c.self_collision_softness = yaml::readNumberIn(l["self_collision_softness_m"], src,
                                                 "limits.self_collision_softness_m", 0.001, 1.0);
  const YAML::Node w = yaml::requireMap(root, "weights", src, "weights");
  yaml::onlyKeys(w, src, "weights",
                 {"terminal_posture", "wheel_speed_difference", "smoothness_base",
                  "smoothness_base_rotation", "smoothness_joints", "smoothness_wheels",
                  "arm_effort", "base_attitude", "wheel_rolling_step", "base_height_step"});
  c.w_terminal_posture =
      yaml::readNumberIn(w["terminal_posture"], src, "weights.terminal_posture", 0.0, 1e9);
  c.w_wheel_speed_difference = yaml::readNumberIn(w["wheel_speed_difference"], src,
                                                  "weights.wheel_speed_difference", 0.0, 1e9);
  c.w_smoothness_base =
      yaml::readNumberIn(w["smoothness_base"], src, "weights.smoothness_base", 0.0, 1e9);
  c.w_smoothness_base_rotation = yaml::readNumberIn(w["smoothness_base_rotation"], src,
                                                    "weights.smoothness_base_rotation", 0.0, 1e9);
  c.w_smoothness_joints =
      yaml::readNumberIn(w["smoothness_joints"], src, "weights.smoothness_joints", 0.0, 1e9);
  c.w_smoothness_wheels =
      yaml::readNumberIn(w["smoothness_wheels"], src, "weights.smoothness_wheels", 0.0, 1e9);
  c.w_arm_effort = yaml::readNumberIn(w["arm_effort"], src, "weights.arm_effort", 0.0, 1e9);
  c.w_base_attitude =
      yaml::readNumberIn(w["base_attitude"], src, "weights.base_attitude", 0.0, 1e9);
  if (w["wheel_rolling_step"])
    c.w_wheel_rolling_step =
        yaml::readNumberIn(w["wheel_rolling_step"], src, "weights.wheel_rolling_step", 0.0, 1e9);
  if (w["base_height_step"])
    c.w_base_height_step =
        yaml::readNumberIn(w["base_height_step"], src, "weights.base_height_step", 0.0, 1e9);
  const YAML::Node ip = yaml::requireMap(root, "ipopt", src, "ipopt");
  yaml::onlyKeys(ip, src, "ipopt",
                 {"tol",
                  "constr_viol_tol",
                  "max_iter",
                  "acceptable_tol",
                  "acceptable_constr_viol_tol",
                  "acceptable_iter",
                  "acceptable_obj_change_tol",
                  "mu_strategy",
                  "mu_oracle",
                  "alpha_for_y",
                  "linear_solver",
                  "hessian",
                  "limited_memory_aug_solver",
                  "print_level",
                  "newton_after",
                  "hessian_multiplier_floor",
                  "newton_regularization",
                  "hessian_without",
                  "hessian_multiplier_floors",
                  "warm_start_mu",
                  "warm_start_push",
                  "mumps_ordering",
                  "jacobian_regularization",
                  "min_refinement_steps",
                  "drive",
                  "step"});
  c.ipopt.tolerance = yaml::readNumberIn(ip["tol"], src, "ipopt.tol", 1e-14, 1.0);
  c.ipopt.constraint_tolerance =
      yaml::readNumberIn(ip["constr_viol_tol"], src, "ipopt.constr_viol_tol", 1e-14, 1.0);
  c.ipopt.max_iterations =
      static_cast<int>(yaml::readNumberIn(ip["max_iter"], src, "ipopt.max_iter", 0, 1e6));
  c.ipopt.acceptable_tolerance =
      yaml::readNumberIn(ip["acceptable_tol"], src, "ipopt.acceptable_tol", 1e-14, 1e3);
  c.ipopt.acceptable_constraint_tolerance = yaml::readNumberIn(
      ip["acceptable_constr_viol_tol"], src, "ipopt.acceptable_constr_viol_tol", 1e-14, 1.0);
  c.ipopt.acceptable_iterations = static_cast<int>(
      yaml::readNumberIn(ip["acceptable_iter"], src, "ipopt.acceptable_iter", 0, 1e6));
  // A word from a fixed list, at key in map m (element names it in errors).
  // A word from a fixed list: node n (its parent m gives the line where n is missing).
  const auto wordAt = [&](const YAML::Node& n, const YAML::Node& m, const std::string& el,
                          const auto& allowed) {
    if (!n || !n.IsScalar())
      model::throwModelError(src, yaml::lineOf(n ? n : m), el, "expected a word");
    for (const char* a : allowed)
      if (n.Scalar() == a) return n.Scalar();
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    model::throwModelError(src, yaml::lineOf(n), el,
                           "expected one of " + list + ", got '" + n.Scalar() + "'");
  };
  const auto wordIn = [&](const YAML::Node& m, const std::string& element, const char* key,
                          const std::vector<const char*>& allowed) {
    return wordAt(m[key], m, element + "." + key, allowed);
  };
  const auto word = [&](const char* key, const std::vector<const char*>& allowed) {
    return wordIn(ip, "ipopt", key, allowed);
  };
  const std::vector<const char*> kAug{"sherman-morrison", "extended"},
      kOracle{"quality-function", "loqo", "probing"},
      kAlphaY{"primal", "full", "min-dual-infeas",      "bound-mult",
              "min",    "max",  "safer-min-dual-infeas"};
  c.ipopt.acceptable_objective_change = yaml::readNumberIn(
      ip["acceptable_obj_change_tol"], src, "ipopt.acceptable_obj_change_tol", 1e-14, 1e20);
  if (ip["min_refinement_steps"])
    c.ipopt.min_refinement_steps = static_cast<int>(
        wholeNumberIn(ip["min_refinement_steps"], "ipopt.min_refinement_steps", 0, 100));
  if (ip["print_level"])
    c.ipopt.print_level =
        static_cast<int>(yaml::readNumberIn(ip["print_level"], src, "ipopt.print_level", 0, 12));
  c.ipopt.mu_strategy = word("mu_strategy", {"adaptive", "monotone"});
  const std::vector<const char*> kLinear{"mumps", "normal-equations"};
  if (ip["hessian"]) c.ipopt.hessian = word("hessian", {"limited-memory", "cost", "exact"});
  if (ip["hessian_multiplier_floor"])
    c.ipopt.hessian_multiplier_floor = yaml::readNumberIn(
        ip["hessian_multiplier_floor"], src, "ipopt.hessian_multiplier_floor", 0.0, 1e6);
  if (ip["warm_start_mu"])
    c.ipopt.warm_start_mu =
        yaml::readNumberIn(ip["warm_start_mu"], src, "ipopt.warm_start_mu", 1e-14, 1e3);
  if (ip["warm_start_push"])
    c.ipopt.warm_start_push =
        yaml::readNumberIn(ip["warm_start_push"], src, "ipopt.warm_start_push", 1e-14, 0.5);
  const auto choices = [&](const YAML::Node& m, const std::string& el) {
    PlannerConfig::AlgorithmChoices a;
    if (m["linear_solver"]) a.linear_solver = wordIn(m, el, "linear_solver", kLinear);
    if (m["mumps_ordering"]) {
      std::vector<const char*> names;
      for (const auto& named : nlp::kMumpsOrderings) names.push_back(named.first);
      a.mumps_ordering = wordIn(m, el, "mumps_ordering", names);
    }
    if (m["jacobian_regularization"])
      a.jacobian_regularization =
          wordIn(m, el, "jacobian_regularization", {"always", "when-singular"});
    if (m["limited_memory_aug_solver"])
      a.limited_memory_aug_solver = wordIn(m, el, "limited_memory_aug_solver", kAug);
    if (m["mu_oracle"]) a.mu_oracle = wordIn(m, el, "mu_oracle", kOracle);
    if (m["alpha_for_y"]) a.alpha_for_y = wordIn(m, el, "alpha_for_y", kAlphaY);
    if (m["newton_after"])
      a.newton_after = wholeNumberIn(m["newton_after"], el + ".newton_after", 0, 1e6);
    if (m["newton_regularization"]) {
      const std::string rl = el + ".newton_regularization";
      const YAML::Node r = yaml::requireMap(m, "newton_regularization", src, rl);
      yaml::onlyKeys(r, src, rl, {"first", "increase", "carry_until"});
      if (r["first"])
        a.hessian_perturbation_first =
            yaml::readNumberIn(r["first"], src, rl + ".first", 1e-20, 1e6);
      if (r["increase"])
        a.hessian_perturbation_increase =
            yaml::readNumberIn(r["increase"], src, rl + ".increase", 1.01, 1e3);
      if (r["carry_until"])
        a.hessian_regularization_carry_until =
            yaml::readNumberIn(r["carry_until"], src, rl + ".carry_until", 0.0, 1e6);
    }
    if (const YAML::Node h = m["hessian_without"]) {
      const std::string hl = el + ".hessian_without";
      if (!h.IsSequence())
        model::throwModelError(src, yaml::lineOf(h), hl,
                               "expected a list of constraint sets, e.g. [support_polygon]");
      std::vector<std::string> names;
      for (std::size_t i = 0; i < h.size(); ++i)
        names.push_back(wordAt(h[i], h, hl + "[" + std::to_string(i) + "]", kConstraintSets));
      a.hessian_without = names;
    }
    if (m["hessian_multiplier_floors"]) {
      const std::string fl = el + ".hessian_multiplier_floors";
      const YAML::Node f = yaml::requireMap(m, "hessian_multiplier_floors", src, fl);
      std::map<std::string, double> floors;
      for (const auto& kv : f) {
        const std::string set = wordAt(kv.first, f, fl, kConstraintSets);
        floors[set] = yaml::readNumberIn(kv.second, src, fl + "." + set, 0.0, 1e6);
      }
      a.hessian_multiplier_floors = floors;
    }
    return a;
  };
  choices(ip, "ipopt").applyTo(c.ipopt);  // shared by both maneuvers
  for (const char* maneuver : {"drive", "step"}) {
    if (!ip[maneuver]) continue;
    const std::string el = std::string("ipopt.") + maneuver;
    const YAML::Node m = yaml::requireMap(ip, maneuver, src, el);
    yaml::onlyKeys(m, src, el,
                   {"linear_solver", "mumps_ordering", "jacobian_regularization",
                    "limited_memory_aug_solver", "mu_oracle", "alpha_for_y", "newton_after",
                    "newton_regularization", "hessian_without", "hessian_multiplier_floors"});
    (std::string(maneuver) == "drive" ? c.drive_ipopt : c.step_ipopt) = choices(m, el);
  }
  return c;
}

PlannerConfig loadPlannerConfig(const std::string& path) {
  return parsePlannerConfig(model::yaml::readFileText(path), path);
}

std::string defaultPlannerPath() { return model::assetPath("plan/planner.yaml"); }

}  // namespace walkex::plan
