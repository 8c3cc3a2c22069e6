#include "walkex/plan/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <memory>
#include <random>
#include <utility>

#include "walkex/common/check.hpp"

#include "walkex/model/kinematics.hpp"
#include "walkex/plan/collocation.hpp"
#include "walkex/plan/constraints.hpp"
#include "walkex/plan/costs.hpp"
#include "walkex/plan/nlp/local_qp.hpp"
#include "walkex/plan/plan_kinematics.hpp"

namespace walkex::plan {
namespace {}  // namespace

/// The problem and what its components refer to (stable addresses).
struct Built {
  std::unique_ptr<PlanKinematics> kin;
  std::unique_ptr<Grid> grid;
  std::unique_ptr<LegFrames> legs;
  nlp::Problem problem;
  bool warm_started = false;  ///< the first guess was the warm plan (it had this problem's shape)
  const nlp::Duals* warm_duals =
      nullptr;  ///< the warm plan's multipliers, when it has this problem's nodes
};

namespace {

/// s²(3 − 2s) of the plan's time fraction s, and its rate over a plan of `duration`.
std::pair<double, double> smoothstep(double s, double duration) {
  return {s * s * (3 - 2 * s), 6 * s * (1 - s) / duration};
}

std::unique_ptr<Built> buildDrive(const model::Model& model, const terrain::HeightField& map,
                                  const PlannerConfig& cfg, const CollisionCovers& covers,
                                  const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                  int intervals, double duration, const Plan* warm,
                                  const Gait& gait = {}, double clearance = 0.0) {
  auto b = std::make_unique<Built>();
  b->kin = std::make_unique<PlanKinematics>(model);
  PlanKinematics& kin = *b->kin;
  const int nx = kin.nx();
  b->grid = std::make_unique<Grid>(intervals, duration, nx, cfg.transcription.points_per_interval);
  const Grid& grid = *b->grid;
  b->legs = std::make_unique<LegFrames>(model);
  const LegFrames& legs = *b->legs;
  const int nodes = grid.nodes();

  const Eigen::VectorXd x0 = kin.planCoordinates(q_start);
  const double yaw_goal = x0[5] + std::remainder(goal.yaw - x0[5], 2.0 * M_PI);
  nlp::VariableSet X("x", nodes * nx), XD("xd", nodes * nx);
  for (int k = 0; k < nodes; ++k) {
    const int o = k * nx;
    for (const model::Joint& j : model.joints()) {
      const int i = j.u_index;
      if (!j.continuous) {  // inside by the margin (the start node is fixed below)
        X.lower[o + i] = j.limits.lower + cfg.limits.joint_limit_margin;
        X.upper[o + i] = j.limits.upper - cfg.limits.joint_limit_margin;
      }
      XD.lower[o + i] = -j.limits.velocity;
      XD.upper[o + i] = j.limits.velocity;
    }
    for (int i = 3; i < 5; ++i) {
      X.lower[o + i] = -cfg.limits.baseRollPitchMax();
      X.upper[o + i] = cfg.limits.baseRollPitchMax();
    }
    for (int i = 0; i < 3; ++i) XD.lower[o + i] = -2.0, XD.upper[o + i] = 2.0;
    for (int i = 3; i < 6; ++i)
      XD.lower[o + i] = -cfg.limits.baseAngularRateMax(),
                   XD.upper[o + i] = cfg.limits.baseAngularRateMax();
  }
  // Start: where the machine stands, at rest. Goal: the base pose, at rest.
  X.lower.head(nx) = X.upper.head(nx) = x0;
  XD.lower.head(nx).setZero();
  XD.upper.head(nx).setZero();
  const int last = (nodes - 1) * nx;
  X.lower[last + 0] = X.upper[last + 0] = goal.x;
  X.lower[last + 1] = X.upper[last + 1] = goal.y;
  X.lower[last + 5] = X.upper[last + 5] = yaw_goal;
  XD.lower.segment(last, nx).setZero();
  XD.upper.segment(last, nx).setZero();

  // First guess: a warm plan, or the base on the straight line (smoothstep in time), the joints
  // where they are, the wheels turning with the distance covered. A warm plan with other nodes
  // (a neighbouring goal's drive: another duration) is resampled at the same fractions of its
  // duration, its rates scaled by the durations' ratio.
  b->warm_started = warm && warm->x.rows() == nx && warm->xd.rows() == nx &&
                    warm->xd.cols() == warm->x.cols() &&
                    (warm->x.cols() == nodes || (warm->x.cols() >= 2 && warm->duration > 0.0));
  if (b->warm_started) {
    if (warm->x.cols() == nodes)
      b->warm_duals = &warm->report.duals;  // used if they fit this problem's rows
    if (warm->x.cols() == nodes) {
      const double rate = warm->duration > 0.0 ? warm->duration / duration : 1.0;
      for (int k = 0; k < nodes; ++k) {
        X.values.segment(k * nx, nx) = warm->x.col(k);
        XD.values.segment(k * nx, nx) = rate * warm->xd.col(k);
      }
    } else {
      const Grid from(static_cast<int>(warm->x.cols()) - 1, warm->duration, nx);
      const Eigen::Map<const Eigen::VectorXd> wx(warm->x.data(), warm->x.size()),
          wxd(warm->xd.data(), warm->xd.size());
      Eigen::VectorXd x(nx), xd(nx);
      for (int k = 0; k < nodes; ++k) {
        from.evaluate(from.at(warm->duration * k / (nodes - 1)), wx, wxd, x, xd);
        X.values.segment(k * nx, nx) = x;
        XD.values.segment(k * nx, nx) = xd * (warm->duration / duration);
      }
    }
    // A plan of another goal is bent onto this one: the base's end moved by what the goals
    // differ, smoothstep in time. The plan of this very goal (offsets exactly zero) stays as it is.
    const auto end = warm->x.col(warm->x.cols() - 1);
    const std::array<std::pair<int, double>, 3> moved{
        {{0, goal.x - end[0]}, {1, goal.y - end[1]}, {5, yaw_goal - end[5]}}};
    for (int k = 0; k < nodes; ++k) {
      const auto [h, hd] = smoothstep(static_cast<double>(k) / (nodes - 1), duration);
      for (const auto& [i, d] : moved) {
        if (d == 0.0) continue;
        X.values[k * nx + i] += h * d;
        XD.values[k * nx + i] += hd * d;
      }
    }
  } else {
    const Eigen::Vector3d delta(goal.x - x0[0], goal.y - x0[1], yaw_goal - x0[5]);
    const double dist = delta.head<2>().norm();
    for (int k = 0; k < nodes; ++k) {
      const auto [h, hd] = smoothstep(static_cast<double>(k) / (nodes - 1), duration);
      Eigen::VectorXd x = x0, xd = Eigen::VectorXd::Zero(nx);
      x[0] += h * delta.x(), x[1] += h * delta.y(), x[5] += h * delta.z();
      xd[0] = hd * delta.x(), xd[1] = hd * delta.y(), xd[5] = hd * delta.z();
      for (int l = 0; l < 4; ++l) {
        x[legs.wheel_index[l]] += h * dist / cfg.wheel_radius;
        xd[legs.wheel_index[l]] = hd * dist / cfg.wheel_radius;
      }
      X.values.segment(k * nx, nx) =
          x.cwiseMax(X.lower.segment(k * nx, nx)).cwiseMin(X.upper.segment(k * nx, nx));
      XD.values.segment(k * nx, nx) =
          xd.cwiseMax(XD.lower.segment(k * nx, nx)).cwiseMin(XD.upper.segment(k * nx, nx));
    }
  }
  b->problem.addVariables(std::move(X));
  b->problem.addVariables(std::move(XD));

  // Each wheel keeps the ground offset it starts with (tyre deflection, sinkage).
  std::array<double, 4> offset{};
  kin.setState(x0);
  {
    Eigen::Matrix3Xd J(3, nx);
    Eigen::Vector3d p;
    for (int l = 0; l < 4; ++l) {
      kin.point(legs.hub_body[l], legs.hub_offset[l], p, J);
      offset[l] = p.z() - cfg.wheel_radius - map.height(p.x(), p.y());
    }
  }
  const auto leftOut = [&](const std::string& name) {
    return std::find(cfg.leave_out.begin(), cfg.leave_out.end(), name) != cfg.leave_out.end();
  };
  // The start is fixed: the rows there are constants, and the equalities' zero rows made the
  // first KKT matrices singular (each factored again by Ipopt with δ_c). The end is at rest: rows
  // of the rates alone are 0 there whatever the positions.
  enum class End { kKeep, kOmit };
  const auto add = [&](std::unique_ptr<SampleConstraint> c, End end = End::kKeep) {
    c->omitStart();
    if (end == End::kOmit) c->omitEnd();
    if (!leftOut(c->name())) b->problem.addConstraints(std::move(c));
  };
  add(std::make_unique<WheelContact>(grid, kin, legs, map, cfg.wheel_radius, offset, gait,
                                     clearance, cfg.limits.swing_clearance_inset_s));
  add(std::make_unique<WheelRolling>(grid, kin, legs, cfg.wheel_radius, gait,
                                     !leftOut("side_slip")),
      End::kOmit);
  add(std::make_unique<SupportPolygon>(grid, kin, legs, cfg.limits.stability_margin_m, gait,
                                       grid.dt() / cfg.transcription.points_per_interval + 1e-9));
  if (cfg.limits.min_base_height_m > 0.0)
    add(std::make_unique<BaseClearance>(grid, kin, map, cfg.limits.min_base_height_m));
  add(std::make_unique<ShovelSpeed>(grid, kin, cfg.limits.shovel_speed_mps), End::kOmit);
  add(std::make_unique<JointLimitsAlong>(
      grid, kin, cfg.limits.joint_limit_margin, x0,
      cfg.transcription.joint_limit_rows_at_nodes.of(gait.stepping())));
  if (cfg.limits.self_collision_constraint)
    add(std::make_unique<SelfCollision>(grid, kin, covers.covers, covers.pairs,
                                        cfg.limits.self_collision_min_distance_m,
                                        cfg.limits.self_collision_softness_m));

  const Eigen::VectorXd nominal = kin.planCoordinates(
      goal.end_posture.size() > 0 ? goal.end_posture : model.nominalConfiguration());
  std::vector<int> posture, arm, wheels;
  Eigen::VectorXd smooth = Eigen::VectorXd::Constant(nx, cfg.weights.smoothness_joints);
  smooth.head<3>().setConstant(cfg.weights.smoothness_base);
  smooth.segment<3>(3).setConstant(
      cfg.weights.smoothness_base_rotation);  // turning the base costs more than crabbing
  for (const model::Joint& j : model.joints()) {
    if (j.continuous && j.name.ends_with("_WHEEL")) {
      smooth[j.u_index] = cfg.weights.smoothness_wheels;
      wheels.push_back(j.u_index);
      continue;
    }
    posture.push_back(j.u_index);
    if (j.leg < 0) arm.push_back(j.u_index);
  }
  b->problem.addCost(
      std::make_unique<TerminalPosture>(grid, nominal, posture, cfg.weights.terminal_posture));
  b->problem.addCost(std::make_unique<WheelSpeedDifference>(
      grid,
      std::vector<std::array<int, 2>>{{legs.wheel_index[0], legs.wheel_index[1]},
                                      {legs.wheel_index[2], legs.wheel_index[3]}},
      cfg.wheel_radius, cfg.weights.wheel_speed_difference));
  b->problem.addCost(std::make_unique<Smoothness>(grid, smooth));
  b->problem.addCost(std::make_unique<RateEffort>("arm_effort", grid, arm, cfg.weights.arm_effort));
  if (gait.stepping() && cfg.weights.wheel_rolling_step > 0.0)
    b->problem.addCost(std::make_unique<RateEffort>("wheel_rolling", grid, wheels,
                                                    cfg.weights.wheel_rolling_step));
  b->problem.addCost(std::make_unique<BaseHold>(
      "base_attitude", grid, std::vector<std::pair<int, double>>{{3, 0.0}, {4, 0.0}},
      cfg.weights.base_attitude));
  if (gait.stepping() && cfg.weights.base_height_step > 0.0)
    b->problem.addCost(std::make_unique<BaseHold>("base_height", grid,
                                                  std::vector<std::pair<int, double>>{{2, x0[2]}},
                                                  cfg.weights.base_height_step));
  return b;
}

double driveDuration(const PlannerConfig& cfg, const Eigen::VectorXd& q_start,
                     const DriveGoal& goal) {
  if (goal.duration > 0.0) return goal.duration;
  const double dist = std::hypot(goal.x - q_start[0], goal.y - q_start[1]);
  return std::max(
      cfg.transcription.min_duration_s,
      1.5 * dist / cfg.transcription.drive_speed_mps);  // room to speed up and slow down
}

int intervalsFor(const PlannerConfig& cfg, double duration) {
  return std::max(2, static_cast<int>(std::ceil(duration * cfg.transcription.intervals_per_s)));
}

}  // namespace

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

Plan Planner::solveAndSample(Built& built, double duration, int intervals, double control_dt,
                             const Gait& gait) const {
  Built* b = &built;
  Plan plan;
  // A cold start's first guess corrected by the problem's own QP at it, `steps` times (docs/plan.md
  // "A first guess from the local QP"): the straight line keeps no wheel rolling; the QP's
  // solution keeps every constraint to first order, at the cost of a convex solve.
  const auto t0 = std::chrono::steady_clock::now();
  const int steps =
      b->warm_started ? 0 : cfg_.transcription.first_guess_qp_steps.of(gait.stepping());
  const nlp::IpoptOptions qp_options = nlp::forQuadraticProblem(cfg_.ipoptFor(gait.stepping()));
  nlp::Duals qp_duals;  // the last QP's: the problem's own variables and rows, linearized
  for (int i = 0; i < steps; ++i) {
    Eigen::VectorXd x(b->problem.variableCount());
    b->problem.start(x);
    nlp::Problem qp = nlp::localQp(b->problem, x);
    const nlp::SolveReport r = nlp::solve(qp, qp_options);
    plan.first_guess.qp_iterations += r.iterations;
    if (!r.success) break;  // the guess stays where it was
    ++plan.first_guess.qp_steps;
    qp_duals = r.duals;
    for (size_t k = 0; k < qp.variableSets().size(); ++k)
      b->problem.variableSets()[k].values = qp.variableSets()[k].values;
  }
  plan.first_guess.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // A warm plan's multipliers start the solve with its values (a primal-dual warm start; with the
  // Newton finish, straight into its Newton phase) when they are of this problem's rows.
  const nlp::Duals* duals =
      b->warm_duals != nullptr &&
              b->warm_duals->fit(b->problem.variableCount(), b->problem.constraintCount())
          ? b->warm_duals
          : nullptr;
  plan.warm_multipliers = duals != nullptr;
  plan.left_out = cfg_.leave_out;
  nlp::IpoptOptions options = cfg_.ipoptFor(gait.stepping());
  // Else from the QP's multipliers: at the QP's solution they are the linearized problem's, a
  // start nearer the NLP's than Ipopt's own (docs/plan.md "The QP first guess's multipliers").
  const auto& qp_multipliers = cfg_.transcription.first_guess_qp_multipliers;
  if (duals == nullptr && qp_multipliers && plan.first_guess.qp_steps > 0 &&
      qp_duals.fit(b->problem.variableCount(), b->problem.constraintCount())) {
    duals = &qp_duals;
    options.warm_start_mu = qp_multipliers->mu;
    options.warm_start_push = qp_multipliers->push;
    plan.first_guess.multipliers = true;
  }
  plan.report = nlp::solve(b->problem, options, progress_, duals);
  plan.report.solve_time_s += plan.first_guess.seconds;  // the whole solve
  plan.duration = duration;
  plan.intervals = intervals;
  plan.warm_started = b->warm_started;
  const int nx = b->kin->nx(), nodes = b->grid->nodes();
  const Eigen::VectorXd& X = b->problem.variableSets()[0].values;
  const Eigen::VectorXd& XD = b->problem.variableSets()[1].values;
  Eigen::VectorXd all(X.size() + XD.size());
  all << X, XD;
  plan.costs = b->problem.costBreakdown(all.data());
  plan.x = Eigen::Map<const Eigen::MatrixXd>(X.data(), nx, nodes);
  plan.xd = Eigen::Map<const Eigen::MatrixXd>(XD.data(), nx, nodes);

  // The spline at the control rate, and what follows from it.
  const int n = static_cast<int>(std::floor(duration / control_dt + 1e-9)) + 1;
  std::vector<interface::ReferencePoint> pts(n, interface::ReferencePoint(model_));
  model::Data data(model_);
  Eigen::VectorXd x(nx), xd(nx);
  const int shovel = model_.frameId("SHOVEL");
  std::array<int, 4> hubs{};
  for (int l = 0; l < 4; ++l)
    hubs[l] = model_.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER");
  ClosestApproachTracker closest(shapes_);  // the plan's own FCL check, on the same kinematics
  for (int i = 0; i < n; ++i) {
    const double t = std::min(duration, i * control_dt);
    b->grid->evaluate(b->grid->at(t), X, XD, x, xd);
    interface::ReferencePoint& p = pts[i];
    p.q = b->kin->modelConfiguration(x);
    p.u = b->kin->modelVelocity(x, xd);
    model::forwardKinematics(model_, data, p.q, p.u);
    for (int l = 0; l < 4; ++l) {
      const model::Vector6d v =
          model::frameVelocity(model_, data, hubs[l], model::ReferenceFrame::kWorldAligned);
      const Eigen::Vector3d d(0.0, 0.0, -cfg_.wheel_radius);
      p.wheel_position[l] = data.p_frame[hubs[l]] + d;
      p.wheel_velocity[l] = v.head<3>() + v.tail<3>().cross(d);
      p.stance[l] = !gait.inSwing(l, t);
    }
    p.shovel_position = data.p_frame[shovel];
    p.shovel_orientation = Eigen::Quaterniond(data.R_frame[shovel]);
    p.shovel_twist =
        model::frameVelocity(model_, data, shovel, model::ReferenceFrame::kWorldAligned);
    closest.add(data, control_dt * i);  // the time the reference gives the point
  }
  plan.reference = interface::Reference(0.0, control_dt, std::move(pts));
  plan.self_collision = closest.result();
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

Gait stepGait(const StepGoal& s, double& duration) {
  Gait gait;
  double t = s.settle_s;
  for (int c = 0; c < s.cycles; ++c)
    for (int leg : s.order) {
      t += s.shift_s;
      gait.swing[leg].emplace_back(t, t + s.swing_s);
      t += s.swing_s;
    }
  duration = t + s.settle_s;
  return gait;
}

/// The step problem: the base's goal from the start's frame, the gait's timing, its intervals.
struct StepProblem {
  Gait gait;
  double duration = 0.0;
  int intervals = 0;
  std::unique_ptr<Built> built;
};

StepProblem buildStep(const model::Model& model, const terrain::HeightField& map,
                      const PlannerConfig& cfg, const CollisionCovers& covers,
                      const Eigen::VectorXd& q_start, const StepGoal& s,
                      const Plan* warm = nullptr) {
  StepProblem p;
  p.gait = stepGait(s, p.duration);
  const Eigen::Matrix3d R = model::baseQuaternion(q_start).normalized().toRotationMatrix();
  const double yaw0 = std::atan2(R(1, 0), R(0, 0));
  DriveGoal goal;
  goal.x = q_start[0] + std::cos(yaw0) * s.forward - std::sin(yaw0) * s.left;
  goal.y = q_start[1] + std::sin(yaw0) * s.forward + std::cos(yaw0) * s.left;
  goal.yaw = yaw0 + s.turn;
  goal.duration = p.duration;
  p.intervals = intervalsFor(cfg, p.duration);
  p.built = buildDrive(model, map, cfg, covers, q_start, goal, p.intervals, p.duration, warm,
                       p.gait, s.clearance);
  return p;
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

nlp::SolveReport Planner::checkDerivatives(const Eigen::VectorXd& q_start, const StepGoal& goal,
                                           int warm_iterations) const {
  // At the straight-line guess the cost is ~5e4 and forward differences at 1e-7 carry round-off
  // of ε|f|/h ≈ 1e-4 in every gradient entry; a few iterations in it is small, the swings are
  // lifted and the stance triangles loaded: the point says more and the check is sharper.
  Plan warm;
  if (warm_iterations > 0) {
    StepProblem first = buildStep(model_, map_, cfg_, covers_, q_start, goal);
    nlp::IpoptOptions o = cfg_.ipopt.common();
    o.max_iterations = warm_iterations;
    nlp::solve(first.built->problem, o);
    const int nx = first.built->kin->nx(), nodes = first.built->grid->nodes();
    warm.x = Eigen::Map<const Eigen::MatrixXd>(first.built->problem.variableSets()[0].values.data(),
                                               nx, nodes);
    warm.xd = Eigen::Map<const Eigen::MatrixXd>(
        first.built->problem.variableSets()[1].values.data(), nx, nodes);
  }
  StepProblem p =
      buildStep(model_, map_, cfg_, covers_, q_start, goal, warm_iterations > 0 ? &warm : nullptr);
  nlp::IpoptOptions o = cfg_.ipopt.common();
  o.derivative_test = true;
  return nlp::solve(p.built->problem, o);
}

nlp::SolveReport Planner::checkDerivatives(const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                           int intervals) const {
  auto b = buildDrive(model_, map_, cfg_, covers_, q_start, goal, intervals,
                      driveDuration(cfg_, q_start, goal), nullptr);
  nlp::IpoptOptions o = cfg_.ipopt.common();
  o.derivative_test = true;
  return nlp::solve(b->problem, o);
}

nlp::HessianCheck Planner::checkHessian(const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                        int intervals, unsigned seed, bool with_constraints) const {
  auto b = buildDrive(model_, map_, cfg_, covers_, q_start, goal, intervals,
                      driveDuration(cfg_, q_start, goal), nullptr);
  return checkAt(b->problem, seed, with_constraints);
}

nlp::HessianCheck Planner::checkHessian(const Eigen::VectorXd& q_start, const StepGoal& goal,
                                        int warm_iterations, unsigned seed) const {
  StepProblem p = buildStep(model_, map_, cfg_, covers_, q_start, goal);
  if (warm_iterations > 0) {
    nlp::IpoptOptions o = cfg_.ipopt.common();
    o.max_iterations = warm_iterations;
    nlp::solve(p.built->problem, o);  // leaves the last iterate in the sets' values
  }
  return checkAt(p.built->problem, seed, true);
}

namespace {

Planner::LocalQpSolve solveLocalQp(Built& b, const Plan& at, const nlp::IpoptOptions& options) {
  const int nx = b.kin->nx(), nodes = b.grid->nodes();
  if (at.x.rows() != nx || at.x.cols() != nodes || at.xd.rows() != nx || at.xd.cols() != nodes)
    throw std::invalid_argument("Planner::localQp: the plan has " + std::to_string(at.x.cols()) +
                                " nodes of " + std::to_string(at.x.rows()) +
                                " coordinates, this goal's problem " + std::to_string(nodes) +
                                " of " + std::to_string(nx));
  Eigen::VectorXd point(2 * nx * nodes);
  point << Eigen::Map<const Eigen::VectorXd>(at.x.data(), nx * nodes),
      Eigen::Map<const Eigen::VectorXd>(at.xd.data(), nx * nodes);
  nlp::Problem qp = nlp::localQp(b.problem, point);
  Planner::LocalQpSolve r;
  r.report = nlp::solve(qp, options);
  r.x = Eigen::Map<const Eigen::MatrixXd>(qp.variableSets()[0].values.data(), nx, nodes);
  r.xd = Eigen::Map<const Eigen::MatrixXd>(qp.variableSets()[1].values.data(), nx, nodes);
  return r;
}

}  // namespace

Planner::LocalQpSolve Planner::localQp(const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                       const Plan& at, const nlp::IpoptOptions& options) const {
  const double duration = driveDuration(cfg_, q_start, goal);
  const int intervals = intervalsFor(cfg_, duration);
  auto b = buildDrive(model_, map_, cfg_, covers_, q_start, goal, intervals, duration, nullptr);
  return solveLocalQp(*b, at, options);
}

Planner::LocalQpSolve Planner::localQp(const Eigen::VectorXd& q_start, const StepGoal& goal,
                                       const Plan& at, const nlp::IpoptOptions& options) const {
  StepProblem p = buildStep(model_, map_, cfg_, covers_, q_start, goal);
  return solveLocalQp(*p.built, at, options);
}

}  // namespace walkex::plan
