#include "walkex/plan/planner_diagnostics.hpp"

#include <random>
#include <stdexcept>

#include "formulation.hpp"
#include "walkex/plan/nlp/local_qp.hpp"

namespace walkex::plan {

PlannerDiagnostics::PlannerDiagnostics(const Planner& planner) : planner_(planner) {}

namespace {

nlp::HessianCheck checkAt(nlp::Problem& p, unsigned seed, bool with_constraints) {
  Eigen::VectorXd x(p.variableCount()), lambda(p.constraintCount());
  p.start(x);
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = normal(rng);
  return nlp::checkLagrangianHessian(p, x, lambda, with_constraints);
}

}  // namespace

nlp::SolveReport PlannerDiagnostics::checkDerivatives(const Eigen::VectorXd& q_start,
                                                      const StepGoal& goal,
                                                      int warm_iterations) const {
  // At the straight-line guess the cost is ~5e4 and forward differences at 1e-7 carry round-off
  // of ε|f|/h ≈ 1e-4 in every gradient entry; a few iterations in it is small, the swings are
  // lifted and the stance triangles loaded: the point says more and the check is sharper.
  Plan warm;
  if (warm_iterations > 0) {
    StepProblem first =
        buildStep(planner_.model_, planner_.map_, planner_.cfg_, planner_.covers_, q_start, goal);
    nlp::IpoptOptions o = planner_.cfg_.ipopt.common();
    o.max_iterations = warm_iterations;
    nlp::solve(first.built->problem, o);
    const int nx = first.built->kin->nx(), nodes = first.built->grid->nodes();
    warm.x = Eigen::Map<const Eigen::MatrixXd>(first.built->problem.variableSets()[0].values.data(),
                                               nx, nodes);
    warm.xd = Eigen::Map<const Eigen::MatrixXd>(
        first.built->problem.variableSets()[1].values.data(), nx, nodes);
  }
  StepProblem p = buildStep(planner_.model_, planner_.map_, planner_.cfg_, planner_.covers_,
                            q_start, goal, warm_iterations > 0 ? &warm : nullptr);
  nlp::IpoptOptions o = planner_.cfg_.ipopt.common();
  o.derivative_test = true;
  return nlp::solve(p.built->problem, o);
}

nlp::SolveReport PlannerDiagnostics::checkDerivatives(const Eigen::VectorXd& q_start,
                                                      const DriveGoal& goal, int intervals) const {
  auto b = buildDrive(planner_.model_, planner_.map_, planner_.cfg_, planner_.covers_, q_start,
                      goal, intervals, driveDuration(planner_.cfg_, q_start, goal), nullptr);
  nlp::IpoptOptions o = planner_.cfg_.ipopt.common();
  o.derivative_test = true;
  return nlp::solve(b->problem, o);
}

nlp::HessianCheck PlannerDiagnostics::checkHessian(const Eigen::VectorXd& q_start,
                                                   const DriveGoal& goal, int intervals,
                                                   unsigned seed, bool with_constraints) const {
  auto b = buildDrive(planner_.model_, planner_.map_, planner_.cfg_, planner_.covers_, q_start,
                      goal, intervals, driveDuration(planner_.cfg_, q_start, goal), nullptr);
  return checkAt(b->problem, seed, with_constraints);
}

nlp::HessianCheck PlannerDiagnostics::checkHessian(const Eigen::VectorXd& q_start,
                                                   const StepGoal& goal, int warm_iterations,
                                                   unsigned seed) const {
  StepProblem p =
      buildStep(planner_.model_, planner_.map_, planner_.cfg_, planner_.covers_, q_start, goal);
  if (warm_iterations > 0) {
    nlp::IpoptOptions o = planner_.cfg_.ipopt.common();
    o.max_iterations = warm_iterations;
    nlp::solve(p.built->problem, o);  // leaves the last iterate in the sets' values
  }
  return checkAt(p.built->problem, seed, true);
}

namespace {

PlannerDiagnostics::LocalQpSolve solveLocalQp(Built& b, const Plan& at,
                                              const nlp::IpoptOptions& options) {
  const int nx = b.kin->nx(), nodes = b.grid->nodes();
  if (at.x.rows() != nx || at.x.cols() != nodes || at.xd.rows() != nx || at.xd.cols() != nodes)
    throw std::invalid_argument("PlannerDiagnostics::localQp: the plan has " +
                                std::to_string(at.x.cols()) + " nodes of " +
                                std::to_string(at.x.rows()) + " coordinates, this goal's problem " +
                                std::to_string(nodes) + " of " + std::to_string(nx));
  Eigen::VectorXd point(2 * nx * nodes);
  point << Eigen::Map<const Eigen::VectorXd>(at.x.data(), nx * nodes),
      Eigen::Map<const Eigen::VectorXd>(at.xd.data(), nx * nodes);
  nlp::Problem qp = nlp::localQp(b.problem, point);
  PlannerDiagnostics::LocalQpSolve r;
  r.report = nlp::solve(qp, options);
  r.x = Eigen::Map<const Eigen::MatrixXd>(qp.variableSets()[0].values.data(), nx, nodes);
  r.xd = Eigen::Map<const Eigen::MatrixXd>(qp.variableSets()[1].values.data(), nx, nodes);
  return r;
}

}  // namespace

PlannerDiagnostics::LocalQpSolve PlannerDiagnostics::localQp(
    const Eigen::VectorXd& q_start, const DriveGoal& goal, const Plan& at,
    const nlp::IpoptOptions& options) const {
  const double duration = driveDuration(planner_.cfg_, q_start, goal);
  const int intervals = intervalsFor(planner_.cfg_, duration);
  auto b = buildDrive(planner_.model_, planner_.map_, planner_.cfg_, planner_.covers_, q_start,
                      goal, intervals, duration, nullptr);
  return solveLocalQp(*b, at, options);
}

PlannerDiagnostics::LocalQpSolve PlannerDiagnostics::localQp(
    const Eigen::VectorXd& q_start, const StepGoal& goal, const Plan& at,
    const nlp::IpoptOptions& options) const {
  StepProblem p =
      buildStep(planner_.model_, planner_.map_, planner_.cfg_, planner_.covers_, q_start, goal);
  return solveLocalQp(*p.built, at, options);
}

}  // namespace walkex::plan
