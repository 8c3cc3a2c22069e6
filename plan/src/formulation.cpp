#include "formulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "walkex/model/kinematics.hpp"
#include "walkex/plan/constraints.hpp"
#include "walkex/plan/costs.hpp"
#include "walkex/plan/plan_coordinates.hpp"

namespace walkex::plan {
namespace {

using C = PlanCoordinates;

/// s²(3 − 2s) of the plan's time fraction s, and its rate over a plan of `duration`.
std::pair<double, double> smoothstep(double s, double duration) {
  return {s * s * (3 - 2 * s), 6 * s * (1 - s) / duration};
}

/// The node values and rates with their bounds (eq. 2's roll, pitch and angular-rate limits,
/// the joint limits inside their margin); the start fixed where the machine stands, at rest;
/// the end at the goal's base pose, at rest.
std::pair<nlp::VariableSet, nlp::VariableSet> makeVariables(const model::Model& model,
                                                            const PlannerConfig& cfg, int nodes,
                                                            int nx, const Eigen::VectorXd& x0,
                                                            const DriveGoal& goal,
                                                            double yaw_goal) {
  nlp::VariableSet X("x", nodes * nx), XD("xd", nodes * nx);
  const Eigen::VectorXd& nominal = model.nominalConfiguration();
  for (int k = 0; k < nodes; ++k) {
    const int o = k * nx;
    for (const model::Joint& j : model.joints()) {
      const int i = j.u_index;
      if (!j.continuous)  // inside by the margin (the start node is fixed below)
        std::tie(X.lower[o + i], X.upper[o + i]) =
            plannedJointRange(j, cfg.limits.joint_limit_margin, nominal[j.q_index]);
      XD.lower[o + i] = -j.limits.velocity;
      XD.upper[o + i] = j.limits.velocity;
    }
    for (int i = C::kRoll; i <= C::kPitch; ++i) {
      X.lower[o + i] = -cfg.limits.baseRollPitchMax();
      X.upper[o + i] = cfg.limits.baseRollPitchMax();
    }
    for (int i = C::kBaseX; i <= C::kBaseZ; ++i) XD.lower[o + i] = -2.0, XD.upper[o + i] = 2.0;
    for (int i = C::kRoll; i <= C::kYaw; ++i)
      XD.lower[o + i] = -cfg.limits.baseAngularRateMax(),
                   XD.upper[o + i] = cfg.limits.baseAngularRateMax();
  }
  // Start: where the machine stands, at rest. Goal: the base pose, at rest.
  X.lower.head(nx) = X.upper.head(nx) = x0;
  XD.lower.head(nx).setZero();
  XD.upper.head(nx).setZero();
  const int last = (nodes - 1) * nx;
  X.lower[last + C::kBaseX] = X.upper[last + C::kBaseX] = goal.x;
  X.lower[last + C::kBaseY] = X.upper[last + C::kBaseY] = goal.y;
  X.lower[last + C::kYaw] = X.upper[last + C::kYaw] = yaw_goal;
  XD.lower.segment(last, nx).setZero();
  XD.upper.segment(last, nx).setZero();

  return {std::move(X), std::move(XD)};
}

/// A warm plan as the first guess: resampled at the same fractions of its duration where it has
/// other nodes (a neighbouring goal's drive: another duration), its rates scaled by the
/// durations' ratio; a plan of another goal bent onto this one. False where it has not this
/// problem's coordinates.
bool warmGuess(const Plan* warm, int nodes, int nx, double duration, const DriveGoal& goal,
               double yaw_goal, nlp::VariableSet& X, nlp::VariableSet& XD, Built& built) {
  built.warm_started = warm && warm->x.rows() == nx && warm->xd.rows() == nx &&
                       warm->xd.cols() == warm->x.cols() &&
                       (warm->x.cols() == nodes || (warm->x.cols() >= 2 && warm->duration > 0.0));
  if (built.warm_started) {
    if (warm->x.cols() == nodes)
      built.warm_duals = &warm->report.duals;  // used if they fit this problem's rows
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
    const std::array<std::pair<int, double>, 3> moved{{{C::kBaseX, goal.x - end[C::kBaseX]},
                                                       {C::kBaseY, goal.y - end[C::kBaseY]},
                                                       {C::kYaw, yaw_goal - end[C::kYaw]}}};
    for (int k = 0; k < nodes; ++k) {
      const auto [h, hd] = smoothstep(static_cast<double>(k) / (nodes - 1), duration);
      for (const auto& [i, d] : moved) {
        if (d == 0.0) continue;
        X.values[k * nx + i] += h * d;
        XD.values[k * nx + i] += hd * d;
      }
    }
  }
  return built.warm_started;
}

/// The base on the straight line (smoothstep in time), the joints where they are, the wheels
/// turning with the distance covered; inside the bounds.
void straightLineGuess(const PlannerConfig& cfg, const LegFrames& legs, int nodes, int nx,
                       double duration, const Eigen::VectorXd& x0, const DriveGoal& goal,
                       double yaw_goal, nlp::VariableSet& X, nlp::VariableSet& XD) {
  const Eigen::Vector3d delta(goal.x - x0[C::kBaseX], goal.y - x0[C::kBaseY],
                              yaw_goal - x0[C::kYaw]);
  const double dist = delta.head<2>().norm();
  for (int k = 0; k < nodes; ++k) {
    const auto [h, hd] = smoothstep(static_cast<double>(k) / (nodes - 1), duration);
    Eigen::VectorXd x = x0, xd = Eigen::VectorXd::Zero(nx);
    x[C::kBaseX] += h * delta.x(), x[C::kBaseY] += h * delta.y(), x[C::kYaw] += h * delta.z();
    xd[C::kBaseX] = hd * delta.x(), xd[C::kBaseY] = hd * delta.y(), xd[C::kYaw] = hd * delta.z();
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

/// Each wheel keeps the ground offset it starts with (tyre deflection, sinkage).
std::array<double, 4> groundOffsets(PlanKinematics& kin, const LegFrames& legs,
                                    const terrain::HeightField& map, const PlannerConfig& cfg,
                                    const Eigen::VectorXd& x0) {
  std::array<double, 4> offset{};
  kin.setState(x0);
  {
    Eigen::Matrix3Xd J(3, kin.nx());
    Eigen::Vector3d p;
    for (int l = 0; l < 4; ++l) {
      kin.point(legs.hub_body[l], legs.hub_offset[l], p, J);
      offset[l] = p.z() - cfg.wheel_radius - map.height(p.x(), p.y());
    }
  }
  return offset;
}

/// The constraint sets of Table/eq. 1–3 (what leave_out names is left out).
void addConstraints(Built& built, const terrain::HeightField& map, const PlannerConfig& cfg,
                    const CollisionCovers& covers, const Eigen::VectorXd& x0,
                    const std::array<double, 4>& offset, const Gait& gait, double clearance) {
  const Grid& grid = *built.grid;
  PlanKinematics& kin = *built.kin;
  const LegFrames& legs = *built.legs;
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
    if (!leftOut(c->name())) built.problem.addConstraints(std::move(c));
  };
  add(std::make_unique<WheelContact>(grid, kin, legs, map, cfg.wheel_radius, offset, gait,
                                     clearance, cfg.limits.swing_clearance_inset_s));
  add(std::make_unique<WheelRolling>(grid, kin, legs, cfg.wheel_radius, gait,
                                     !leftOut("side_slip")),
      End::kOmit);
  // The rows hold at the samples; between them, on the control rate's points, the CoM can come
  // up to about a millimetre closer (1.2 mm in the step turn with the body-clearance row on): the
  // rows keep 1 mm more, so the reference the controller gets keeps the margin to within 1 mm.
  constexpr double kBetweenSamples = 0.001;
  add(std::make_unique<SupportPolygon>(grid, kin, legs,
                                       cfg.limits.stability_margin_m + kBetweenSamples, gait,
                                       grid.dt() / cfg.transcription.points_per_interval + 1e-9));
  if (cfg.limits.min_base_height_m > 0.0)
    add(std::make_unique<BaseClearance>(grid, kin, map, cfg.limits.min_base_height_m));
  if (cfg.limits.body_clearance_m > 0.0)
    add(std::make_unique<BodyClearance>(grid, kin, map, covers.ground_points,
                                        cfg.limits.body_clearance_m,
                                        cfg.limits.self_collision_softness_m));
  add(std::make_unique<ShovelSpeed>(grid, kin, cfg.limits.shovel_speed_mps), End::kOmit);
  add(std::make_unique<JointLimitsAlong>(
      grid, kin, cfg.limits.joint_limit_margin, x0,
      cfg.transcription.joint_limit_rows_at_nodes.of(gait.stepping())));
  if (cfg.limits.self_collision_constraint)
    add(std::make_unique<SelfCollision>(grid, kin, covers.covers, covers.pairs,
                                        cfg.limits.self_collision_min_distance_m,
                                        cfg.limits.self_collision_softness_m));
}

/// The costs of eq. 4–5 and the smoothness, effort and attitude terms.
void addCosts(Built& built, const model::Model& model, const terrain::HeightField& map,
              const PlannerConfig& cfg, const Eigen::VectorXd& x0, const DriveGoal& goal,
              const Gait& gait) {
  const Grid& grid = *built.grid;
  PlanKinematics& kin = *built.kin;
  const LegFrames& legs = *built.legs;
  const int nx = kin.nx();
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
  built.problem.addCost(
      std::make_unique<TerminalPosture>(grid, nominal, posture, cfg.weights.terminal_posture));
  built.problem.addCost(std::make_unique<WheelSpeedDifference>(
      grid,
      std::vector<std::array<int, 2>>{{legs.wheel_index[0], legs.wheel_index[1]},
                                      {legs.wheel_index[2], legs.wheel_index[3]}},
      cfg.wheel_radius, cfg.weights.wheel_speed_difference));
  built.problem.addCost(std::make_unique<Smoothness>(grid, smooth));
  built.problem.addCost(
      std::make_unique<RateEffort>("arm_effort", grid, arm, cfg.weights.arm_effort));
  if (gait.stepping() && cfg.weights.wheel_rolling_step > 0.0)
    built.problem.addCost(std::make_unique<RateEffort>("wheel_rolling", grid, wheels,
                                                       cfg.weights.wheel_rolling_step));
  built.problem.addCost(std::make_unique<BaseHold>(
      "base_attitude", grid, std::vector<std::pair<int, double>>{{3, 0.0}, {4, 0.0}},
      cfg.weights.base_attitude));
  if (!gait.stepping() && cfg.weights.base_height_drive > 0.0)
    built.problem.addCost(std::make_unique<BaseHeightOverMap>(
        grid, map, x0[2] - map.height(x0[0], x0[1]), cfg.weights.base_height_drive));
  if (gait.stepping() && cfg.weights.base_height_step > 0.0)
    built.problem.addCost(std::make_unique<BaseHold>(
        "base_height", grid, std::vector<std::pair<int, double>>{{2, x0[2]}},
        cfg.weights.base_height_step));
}

}  // namespace

std::unique_ptr<Built> buildDrive(const model::Model& model, const terrain::HeightField& map,
                                  const PlannerConfig& cfg, const CollisionCovers& covers,
                                  const Eigen::VectorXd& q_start, const DriveGoal& goal,
                                  int intervals, double duration, const Plan* warm,
                                  const Gait& gait, double clearance) {
  auto b = std::make_unique<Built>();
  b->kin = std::make_unique<PlanKinematics>(model);
  PlanKinematics& kin = *b->kin;
  const int nx = kin.nx();
  b->grid = std::make_unique<Grid>(intervals, duration, nx, cfg.transcription.points_per_interval);
  b->legs = std::make_unique<LegFrames>(model);
  const int nodes = b->grid->nodes();
  const Eigen::VectorXd x0 = kin.planCoordinates(q_start);
  const double yaw_goal = x0[C::kYaw] + std::remainder(goal.yaw - x0[C::kYaw], 2.0 * M_PI);
  auto [X, XD] = makeVariables(model, cfg, nodes, nx, x0, goal, yaw_goal);
  if (!warmGuess(warm, nodes, nx, duration, goal, yaw_goal, X, XD, *b))
    straightLineGuess(cfg, *b->legs, nodes, nx, duration, x0, goal, yaw_goal, X, XD);
  b->problem.addVariables(std::move(X));
  b->problem.addVariables(std::move(XD));
  const std::array<double, 4> offset = groundOffsets(kin, *b->legs, map, cfg, x0);
  addConstraints(*b, map, cfg, covers, x0, offset, gait, clearance);
  addCosts(*b, model, map, cfg, x0, goal, gait);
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

StepProblem buildStep(const model::Model& model, const terrain::HeightField& map,
                      const PlannerConfig& cfg, const CollisionCovers& covers,
                      const Eigen::VectorXd& q_start, const StepGoal& s, const Plan* warm) {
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

}  // namespace walkex::plan
