#include "walkex/plan/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <memory>
#include <random>
#include <utility>

#include "walkex/common/check.hpp"

#include "formulation.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/plan/collocation.hpp"
#include "walkex/plan/constraints.hpp"
#include "walkex/plan/costs.hpp"
#include "walkex/plan/nlp/local_qp.hpp"
#include "walkex/plan/plan_kinematics.hpp"

namespace walkex::plan {

Planner::Planner(const model::Model& model, const terrain::HeightField& map, PlannerConfig config)
    : model_(model),
      map_(map),
      cfg_(std::move(config)),
      shapes_(CollisionPairs::heap(model, model.source())),
      covers_(CollisionCovers::of(model, shapes_, cfg_.limits.self_collision_sphere_cell_m)) {
  if (!(cfg_.wheel_radius > 0.0)) cfg_.wheel_radius = model.wheelRadius();  // the URDF's
  for (const std::string& name : cfg_.leave_out)
    if (std::none_of(std::begin(kLeaveOut), std::end(kLeaveOut),
                     [&](const char* k) { return name == k; })) {
      std::string known;
      for (const char* k : kLeaveOut) known += std::string(known.empty() ? "" : ", ") + k;
      throw std::invalid_argument("planner: leave_out '" + name +
                                  "': not a constraint of the problem (expected one of " + known +
                                  ")");
    }
}

namespace {

/// A cold start's first guess corrected by the problem's own QP at it (first_guess_qp_steps;
/// docs/plan-decisions.md "A first guess from the local QP"): the straight line keeps no wheel
/// rolling; the QP's solution keeps every constraint to first order, at the cost of a convex solve.
/// The last QP's multipliers: the problem's own variables and rows, linearized.
nlp::Duals firstGuessQp(Built& built, const PlannerConfig& cfg, const Gait& gait, Plan& plan) {
  const auto t0 = std::chrono::steady_clock::now();
  const int steps =
      built.warm_started ? 0 : cfg.transcription.first_guess_qp_steps.of(gait.stepping());
  const nlp::IpoptOptions qp_options = nlp::forQuadraticProblem(cfg.ipoptFor(gait.stepping()));
  nlp::Duals qp_duals;
  for (int i = 0; i < steps; ++i) {
    Eigen::VectorXd x(built.problem.variableCount());
    built.problem.start(x);
    nlp::Problem qp = nlp::localQp(built.problem, x);
    const nlp::SolveReport r = nlp::solve(qp, qp_options);
    plan.first_guess.qp_iterations += r.iterations;
    if (!r.success) break;  // the guess stays where it was
    ++plan.first_guess.qp_steps;
    qp_duals = r.duals;
    for (size_t k = 0; k < qp.variableSets().size(); ++k)
      built.problem.variableSets()[k].values = qp.variableSets()[k].values;
  }
  plan.first_guess.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return qp_duals;
}

/// The limits hold at the constraint's samples; between them, at the control rate, the spline of a
/// joint planned to rest on its limit (the telescope, retracted) dips past it by up to 0.03 mm. The
/// reference the controller gets stays within the limits, at rest where it touches one.
void clampIntoJointLimits(const model::Model& model, interface::ReferencePoint& p) {
  for (const model::Joint& j : model.joints()) {
    if (j.continuous) continue;
    double& q = p.q[j.q_index];
    double& u = p.u[j.u_index];
    if (q < j.limits.lower) q = j.limits.lower, u = std::max(u, 0.0);
    if (q > j.limits.upper) q = j.limits.upper, u = std::min(u, 0.0);
  }
}

/// The spline at the control rate, and what follows from it (wheel contact points, the shovel);
/// the plan's own FCL check of the arm against the body, on the same kinematics.
void sampleReference(const Built& built, const model::Model& model, const CollisionPairs& shapes,
                     const PlannerConfig& cfg, double duration, double control_dt, const Gait& gait,
                     Plan& plan) {
  const int nx = built.kin->nx();
  const Eigen::VectorXd& X = built.problem.variableSets()[0].values;
  const Eigen::VectorXd& XD = built.problem.variableSets()[1].values;
  const int n = static_cast<int>(std::floor(duration / control_dt + 1e-9)) + 1;
  std::vector<interface::ReferencePoint> pts(n, interface::ReferencePoint(model));
  model::Data data(model);
  Eigen::VectorXd x(nx), xd(nx);
  const int shovel = model.frameId("SHOVEL");
  std::array<int, 4> hubs{};
  for (int l = 0; l < 4; ++l)
    hubs[l] = model.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER");
  ClosestApproachTracker closest(shapes);  // the plan's own FCL check, on the same kinematics
  for (int i = 0; i < n; ++i) {
    const double t = std::min(duration, i * control_dt);
    built.grid->evaluate(built.grid->at(t), X, XD, x, xd);
    interface::ReferencePoint& p = pts[i];
    p.q = built.kin->modelConfiguration(x);
    p.u = built.kin->modelVelocity(x, xd);
    clampIntoJointLimits(model, p);
    model::forwardKinematics(model, data, p.q, p.u);
    for (int l = 0; l < 4; ++l) {
      const model::Vector6d v =
          model::frameVelocity(model, data, hubs[l], model::ReferenceFrame::kWorldAligned);
      const Eigen::Vector3d d(0.0, 0.0, -cfg.wheel_radius);
      p.wheel_position[l] = data.p_frame[hubs[l]] + d;
      p.wheel_velocity[l] = v.head<3>() + v.tail<3>().cross(d);
      p.stance[l] = !gait.inSwing(l, t);
    }
    p.shovel_position = data.p_frame[shovel];
    p.shovel_orientation = Eigen::Quaterniond(data.R_frame[shovel]);
    p.shovel_twist =
        model::frameVelocity(model, data, shovel, model::ReferenceFrame::kWorldAligned);
    closest.add(data, control_dt * i);  // the time the reference gives the point
  }
  plan.reference = interface::Reference(0.0, control_dt, std::move(pts));
  plan.self_collision = closest.result();
}

}  // namespace

Plan Planner::solveAndSample(Built& built, double duration, int intervals, double control_dt,
                             const Gait& gait) const {
  Plan plan;
  const nlp::Duals qp_duals = firstGuessQp(built, cfg_, gait, plan);
  // A warm plan's multipliers start the solve with its values (a primal-dual warm start; with the
  // Newton finish, straight into its Newton phase) when they are of this problem's rows.
  const nlp::Duals* duals =
      built.warm_duals != nullptr &&
              built.warm_duals->fit(built.problem.variableCount(), built.problem.constraintCount())
          ? built.warm_duals
          : nullptr;
  plan.warm_multipliers = duals != nullptr;
  plan.left_out = cfg_.leave_out;
  nlp::IpoptOptions options = cfg_.ipoptFor(gait.stepping());
  // Else from the QP's multipliers: at the QP's solution they are the linearized problem's, a
  // start nearer the NLP's than Ipopt's own (docs/plan-decisions.md "The QP first guess's
  // multipliers").
  const auto& qp_multipliers = cfg_.transcription.first_guess_qp_multipliers;
  if (duals == nullptr && qp_multipliers && plan.first_guess.qp_steps > 0 &&
      qp_duals.fit(built.problem.variableCount(), built.problem.constraintCount())) {
    duals = &qp_duals;
    options.warm_start_mu = qp_multipliers->mu;
    options.warm_start_push = qp_multipliers->push;
    plan.first_guess.multipliers = true;
  }
  options.stop = stop_;
  plan.report = nlp::solve(built.problem, options, progress_, duals);
  plan.report.solve_time_s += plan.first_guess.seconds;  // the whole solve
  plan.duration = duration;
  plan.intervals = intervals;
  plan.warm_started = built.warm_started;
  const int nx = built.kin->nx(), nodes = built.grid->nodes();
  const Eigen::VectorXd& X = built.problem.variableSets()[0].values;
  const Eigen::VectorXd& XD = built.problem.variableSets()[1].values;
  Eigen::VectorXd all(X.size() + XD.size());
  all << X, XD;
  plan.costs = built.problem.costBreakdown(all.data());
  plan.x = Eigen::Map<const Eigen::MatrixXd>(X.data(), nx, nodes);
  plan.xd = Eigen::Map<const Eigen::MatrixXd>(XD.data(), nx, nodes);

  sampleReference(built, model_, shapes_, cfg_, duration, control_dt, gait, plan);
  plan.self_collision_min_distance = cfg_.limits.self_collision_min_distance_m;
  return plan;
}

Plan Planner::drive(const Eigen::VectorXd& q_start, const DriveGoal& goal, double control_dt,
                    const Plan* warm) const {
  checkStart(q_start, control_dt);
  WALKEX_THROW_UNLESS(std::isfinite(goal.x) && std::isfinite(goal.y) && std::isfinite(goal.yaw) &&
                          std::isfinite(goal.duration) && goal.duration >= 0.0,
                      "a finite goal and duration ≥ 0");
  WALKEX_THROW_UNLESS(goal.end_posture.size() == 0 || goal.end_posture.size() == model_.nq(),
                      "end_posture: empty or model.nq() = " + std::to_string(model_.nq()) +
                          " values, got " + std::to_string(goal.end_posture.size()));
  const double duration = driveDuration(cfg_, q_start, goal);
  const int intervals = intervalsFor(cfg_, duration);
  auto b = buildDrive(model_, map_, cfg_, covers_, q_start, goal, intervals, duration, warm);
  return solveAndSample(*b, duration, intervals, control_dt, Gait{});
}

void Planner::checkStart(const Eigen::VectorXd& q_start, double control_dt) const {
  WALKEX_CHECK_SIZE(q_start.size(), model_.nq());
  WALKEX_THROW_UNLESS(q_start.allFinite(), "q_start has a non-finite value");
  WALKEX_THROW_UNLESS(std::isfinite(control_dt) && control_dt > 0.0,
                      "control_dt > 0, got " + std::to_string(control_dt));
}

Plan Planner::step(const Eigen::VectorXd& q_start, const StepGoal& s, double control_dt,
                   const Plan* warm) const {
  checkStart(q_start, control_dt);
  WALKEX_THROW_UNLESS(std::isfinite(s.forward) && std::isfinite(s.left) && std::isfinite(s.turn) &&
                          s.cycles >= 1 && s.clearance >= 0.0 && s.settle_s >= 0.0 &&
                          s.shift_s > 0.0 && s.swing_s > 0.0,
                      "a finite goal, cycles ≥ 1, clearance ≥ 0 and positive phase times");
  StepProblem p = buildStep(model_, map_, cfg_, covers_, q_start, s, warm);
  return solveAndSample(*p.built, p.duration, p.intervals, control_dt, p.gait);
}

}  // namespace walkex::plan
