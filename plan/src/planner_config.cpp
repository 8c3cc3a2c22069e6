#include "walkex/plan/planner_config.hpp"

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/model/load.hpp"

namespace walkex::plan {

void AlgorithmChoices::applyTo(nlp::IpoptOptions& o) const {
  if (hessian_without) o.hessian_without = *hessian_without;
  if (hessian_multiplier_floors) o.hessian_multiplier_floors = *hessian_multiplier_floors;
  if (newton_after) o.newton_after = *newton_after;
  const NewtonRegularization& r = newton_regularization;
  if (r.first) o.hessian_perturbation_first = *r.first;
  if (r.increase) o.hessian_perturbation_increase = *r.increase;
  if (r.carry_until) o.hessian_regularization_carry_until = *r.carry_until;
  if (linear_solver) o.linear_solver = *linear_solver;
  if (mumps_ordering) o.mumps_ordering = *mumps_ordering;
  if (jacobian_regularization) o.jacobian_regularization = *jacobian_regularization;
  if (limited_memory_aug_solver) o.limited_memory_aug_solver = *limited_memory_aug_solver;
  if (mu_oracle) o.mu_oracle = *mu_oracle;
  if (alpha_for_y) o.alpha_for_y = *alpha_for_y;
}

nlp::IpoptOptions IpoptSection::common() const {
  nlp::IpoptOptions o;
  o.tolerance = tol;
  o.constraint_tolerance = constr_viol_tol;
  o.max_iterations = max_iter;
  o.acceptable_tolerance = acceptable_tol;
  o.acceptable_constraint_tolerance = acceptable_constr_viol_tol;
  o.acceptable_iterations = acceptable_iter;
  o.acceptable_objective_change = acceptable_obj_change_tol;
  o.mu_strategy = mu_strategy;
  if (hessian) o.hessian = *hessian;
  if (hessian_multiplier_floor) o.hessian_multiplier_floor = *hessian_multiplier_floor;
  if (warm_start_mu) o.warm_start_mu = *warm_start_mu;
  if (warm_start_push) o.warm_start_push = *warm_start_push;
  if (min_refinement_steps) o.min_refinement_steps = *min_refinement_steps;
  if (print_level) o.print_level = *print_level;
  shared.applyTo(o);
  return o;
}

nlp::IpoptOptions IpoptSection::options(bool stepping) const {
  nlp::IpoptOptions o = common();
  (stepping ? step : drive).applyTo(o);
  return o;
}

PlannerConfig parsePlannerConfig(const std::string& text, const std::string& src,
                                 const std::vector<config::Override>& overrides) {
  PlannerConfig c = config::parseConfig<PlannerConfig>(text, src, overrides);
  c.source = src;
  return c;
}

PlannerConfig loadPlannerConfig(const std::string& path,
                                const std::vector<config::Override>& overrides) {
  return parsePlannerConfig(config::readFileText(path), path, overrides);
}

std::string defaultPlannerPath() { return model::assetPath("plan/planner.yaml"); }

}  // namespace walkex::plan
