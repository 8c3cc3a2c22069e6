// The drive planner: Ipopt's derivative checker on every constraint and cost of the problem; the
// crab drive (3 m forward, 2 m left, heading kept) converges, and its plan — resampled at the
// control rate and checked here independently of the NLP — keeps the wheels rolling without side
// slip, the CoM inside the support polygon, and ends on the goal; crab steering emerges.
#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/constraints/joint_limits_along.hpp"
#include "walkex/plan/planner.hpp"
#include "walkex/plan/planner_diagnostics.hpp"
#include "walkex/plan/self_collision.hpp"
#include "walkex/terrain/generate.hpp"

namespace walkex::plan {
namespace {

struct Fixture {
  model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  terrain::Terrain terrain =
      terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_firm.yaml")), 1);
  PlannerConfig config = loadPlannerConfig(defaultPlannerPath());
  Eigen::VectorXd start() const {
    Eigen::VectorXd q = model.nominalConfiguration();
    q[2] = 0.86;
    return q;
  }
};

Fixture& fx() {
  static Fixture f;
  return f;
}

/// The closest FCL distance of the arm's outer links to the body and the front legs over a plan.
double closestApproach(const Plan& plan) {
  static const CollisionPairs pairs = CollisionPairs::heap(fx().model, model::defaultUrdfPath());
  return closestApproach(fx().model, pairs, plan.reference.points()).distance;
}

/// Over a drive's control samples (every wheel in stance), the largest hub velocity along its
/// horizontal axle (side slip) and the largest rolling error |v·f − r ω| (the hub's speed along
/// its rolling direction against the spin), from the model's own kinematics, not the NLP's.
struct Rolling {
  double side_slip = 0.0, spin_error = 0.0;
};
Rolling rollingOf(const Plan& plan) {
  const model::Model& m = fx().model;
  model::Data data(m);
  Rolling r;
  for (const auto& p : plan.reference.points()) {
    model::forwardKinematics(m, data, p.q, p.u);
    for (int l = 0; l < 4; ++l) {
      const int f = m.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER");
      const Eigen::Vector3d v =
          model::frameVelocity(m, data, f, model::ReferenceFrame::kWorldAligned).head<3>();
      const model::Joint& w = m.joint(m.jointId(std::string(interface::kLegNames[l]) + "_WHEEL"));
      Eigen::Vector3d a = data.R_world[w.body] * m.body(w.body).axis;
      a.z() = 0.0;
      a.normalize();
      r.side_slip = std::max(r.side_slip, std::abs(a.dot(v)));
      const Eigen::Vector3d roll = a.cross(Eigen::Vector3d::UnitZ());
      r.spin_error =
          std::max(r.spin_error, std::abs(roll.dot(v) - fx().model.wheelRadius() * p.u[w.u_index]));
    }
  }
  return r;
}

/// The asset's config with every optional row and cost in the problem (off there).
PlannerConfig everyRow() {
  PlannerConfig c = fx().config;
  c.limits.min_base_height_m = 0.55;
  c.weights.wheel_rolling_step = 0.3;  // stepping only: the step problem's checks see them
  c.weights.base_height_step = 1.0;
  return c;
}

/// The asset's config with the drive on the limited-memory path planner.yaml shipped before the
/// exact Hessian from the start: L-BFGS inside one KKT matrix, then the Newton finish after 100
/// iterations (docs/plan-decisions.md "A Newton finish"). The tests of that path's options start
/// from it.
PlannerConfig limitedMemoryDrive() {
  PlannerConfig c = fx().config;
  c.ipopt.hessian = "limited-memory";
  c.ipopt.drive.limited_memory_aug_solver = "extended";
  c.ipopt.drive.newton_after = 100;
  c.ipopt.drive.hessian_without =
      std::vector<std::string>{};  // its Newton phase: the whole Hessian
  c.ipopt.drive.hessian_multiplier_floors = std::map<std::string, double>{};
  // Run to the optimum: the tests compare optima, and planner.yaml's stop once the cost changes by
  // less than 1e-4 a step left two L-BFGS solves of the drive 3 cm apart (with both the body's
  // clearance row and its height cost in the problem; either alone, they agreed).
  c.ipopt.acceptable_obj_change_tol = 1e-5;
  return c;
}

/// One short round of four steps turning 20°: every swing and stance-triangle constraint, solved
/// in seconds.
StepGoal shortStepTurn() {
  StepGoal g;
  g.turn = 20.0 * M_PI / 180.0;
  g.settle_s = 0.5, g.shift_s = 0.5, g.swing_s = 1.0;
  return g;
}

TEST(Planner, DerivativeCheckerFindsNoWrongEntry) {
  Planner planner(fx().model, fx().terrain.map, everyRow());
  DriveGoal goal{3.0, 2.0, 0.2, 6.0};
  const nlp::SolveReport r = PlannerDiagnostics(planner).checkDerivatives(fx().start(), goal, 3);
  EXPECT_EQ(r.derivative_errors, 0) << r.derivative_report;
}

TEST(Planner, DerivativeCheckerFindsNoWrongEntryInTheStepProblem) {
  Planner planner(fx().model, fx().terrain.map, everyRow());
  // 30 iterations in: the swings lifted, the triangles loaded (at the guess it passes too).
  const nlp::SolveReport r =
      PlannerDiagnostics(planner).checkDerivatives(fx().start(), shortStepTurn(), 30);
  EXPECT_EQ(r.derivative_errors, 0) << r.derivative_report;
}

TEST(Planner, LagrangianHessianMatchesDifferencesOfItsGradient) {
  // ipopt.hessian: exact. Every entry of ∇²f + Σλ∇²g (declared or not) against central
  // differences of ∇f + Jᵀλ, at random multipliers, on the drive problem and on the step problem
  // 30 iterations in (swings lifted, triangles loaded). Ipopt's own second-order checker agreed
  // on the drive problem (0 entries beyond 1e-4) but takes 166 s.
  Planner planner(fx().model, fx().terrain.map, everyRow());
  const DriveGoal drive{3.0, 2.0, 0.2, 6.0};
  for (unsigned seed : {1u, 2u}) {
    const nlp::HessianCheck c =
        PlannerDiagnostics(planner).checkHessian(fx().start(), drive, 3, seed);
    EXPECT_EQ(c.beyond, 0) << "drive, seed " << seed << ": " << c.describe();
  }
  // Without the constraints' curvature the same check fails: it sees the rolling rows' terms.
  const nlp::HessianCheck costs_only =
      PlannerDiagnostics(planner).checkHessian(fx().start(), drive, 3, 1, false);
  EXPECT_GT(costs_only.beyond, 100) << costs_only.describe();
  const nlp::HessianCheck c =
      PlannerDiagnostics(planner).checkHessian(fx().start(), shortStepTurn(), 30, 3);
  EXPECT_EQ(c.beyond, 0) << "step: " << c.describe();
  RecordProperty("worst_relative_error", std::to_string(c.worst));
}

TEST(Planner, AJointsPlannedRangeKeepsItsMarginButNeverLeavesOutItsNominalPosture) {
  // The telescope rests fully retracted, on its lower limit (and, in the twin, on its end stop):
  // planned inside by the margin it would be moved off its rest at the start of every plan.
  const model::Model& m = fx().model;
  const double margin = 0.05;
  const Eigen::VectorXd& nominal = m.nominalConfiguration();
  for (const model::Joint& j : m.joints()) {
    if (j.continuous) continue;
    const double q0 = nominal[j.q_index];
    const auto [lower, upper] = plannedJointRange(j, margin, q0);
    EXPECT_LE(lower, q0) << j.name;
    EXPECT_GE(upper, q0) << j.name;
    EXPECT_GE(lower, j.limits.lower) << j.name;
    EXPECT_LE(upper, j.limits.upper) << j.name;
    if (q0 - j.limits.lower >= margin) {
      EXPECT_DOUBLE_EQ(lower, j.limits.lower + margin) << j.name;
    }
    if (j.limits.upper - q0 >= margin) {
      EXPECT_DOUBLE_EQ(upper, j.limits.upper - margin) << j.name;
    }
  }
  const model::Joint& tele = m.joint(m.jointId("TELE"));
  EXPECT_EQ(plannedJointRange(tele, margin, nominal[tele.q_index]).first, tele.limits.lower);
}

TEST(Planner, CrabDriveConvergesAndItsPlanHoldsTheConstraints) {
  Planner planner(fx().model, fx().terrain.map, fx().config);
  const Eigen::VectorXd q0 = fx().start();
  const DriveGoal goal{q0[0] + 3.0, q0[1] + 2.0, 0.0};
  const Plan plan = planner.drive(q0, goal);
  ASSERT_TRUE(plan.report.success)
      << plan.report.status << " after " << plan.report.iterations << " iterations, violation "
      << plan.report.max_constraint_violation;
  EXPECT_LT(plan.report.max_constraint_violation, 1e-5);
  EXPECT_GT(plan.report.evaluation_time_s, 0.0);  // part of the solve, not all of it
  EXPECT_LT(plan.report.evaluation_time_s, plan.report.solve_time_s);
  RecordProperty("solve_time_s", std::to_string(plan.report.solve_time_s));
  RecordProperty("evaluation_time_s", std::to_string(plan.report.evaluation_time_s));
  RecordProperty("iterations", std::to_string(plan.report.iterations));

  const model::Model& m = fx().model;
  const auto& pts = plan.reference.points();
  // The wheel does not slide sideways, and it spins as fast as it rolls.
  const Rolling rolling = rollingOf(plan);
  RecordProperty("lateral_max_mps", std::to_string(rolling.side_slip));
  EXPECT_LT(rolling.side_slip, 1e-3);
  EXPECT_LT(rolling.spin_error, 1e-3);
  const Eigen::VectorXd& qN = pts.back().q;
  EXPECT_LT(std::hypot(qN[0] - goal.x, qN[1] - goal.y), 0.02);
  // Crab steering: mid-maneuver all four steering angles of one sign, each beyond 10°.
  const Eigen::VectorXd& qm = pts[pts.size() / 2].q;
  int positive = 0, large = 0;
  for (const char* l : interface::kLegNames) {
    const double s = qm[m.joint(m.jointId(std::string(l) + "_STEER")).q_index];
    positive += s > 0;
    large += std::abs(s) > 10.0 * M_PI / 180.0;
  }
  EXPECT_TRUE(positive == 0 || positive == 4) << positive;
  EXPECT_EQ(large, 4);

  // Joint limits at every control sample; the end posture near nominal; the goal's heading.
  for (const auto& p : pts)
    for (const model::Joint& j : m.joints()) {
      if (j.continuous) continue;
      EXPECT_GE(p.q[j.q_index], j.limits.lower - 1e-6) << j.name << " at " << p.t;
      EXPECT_LE(p.q[j.q_index], j.limits.upper + 1e-6) << j.name << " at " << p.t;
    }
  for (const model::Joint& j : m.joints()) {
    if (j.continuous) continue;
    EXPECT_NEAR(qN[j.q_index], m.nominalConfiguration()[j.q_index], 0.1) << j.name;
  }
  // No self-collision: every pair at least d_min apart at every control sample.
  const double closest = closestApproach(plan);
  RecordProperty("self_collision_closest_m", std::to_string(closest));
  EXPECT_NEAR(plan.self_collision.distance, closest, 1e-12);  // what plan.json reports
  EXPECT_GE(closest, fx().config.limits.self_collision_min_distance_m - 1e-3);
  const Eigen::Matrix3d RN = Eigen::Quaterniond(qN[6], qN[3], qN[4], qN[5]).toRotationMatrix();
  EXPECT_LT(std::abs(std::atan2(RN(1, 0), RN(0, 0)) - goal.yaw), 1.0 * M_PI / 180.0);
}

/// The CoM's distance inside the support polygon of the legs in stance (LF → LH → RH → RF), at q.
double stabilityMargin(const model::Model& m, const Eigen::VectorXd& q,
                       const std::array<bool, 4>& stance = {true, true, true, true}) {
  model::Data data(m);
  model::forwardKinematics(m, data, q);
  std::vector<Eigen::Vector2d> poly;
  for (int leg : {0, 2, 3, 1})
    if (stance[leg])
      poly.push_back(
          data.p_frame[m.frameId(std::string(interface::kLegNames[leg]) + "_WHEEL_CENTER")]
              .head<2>());
  double mass = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int b = 0; b < static_cast<int>(m.bodies().size()); ++b) {
    c += m.body(b).mass * (data.p_world[b] + data.R_world[b] * m.body(b).com).head<2>();
    mass += m.body(b).mass;
  }
  c /= mass;
  double margin = 1e9;
  for (size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector2d a = poly[k], d = (poly[(k + 1) % poly.size()] - a).normalized();
    margin = std::min(margin, d.x() * (c.y() - a.y()) - d.y() * (c.x() - a.x()));
  }
  return margin;
}

TEST(Planner, LeavingTheSideSlipRowsOutLetsTheWheelsSlideAndAnUnknownConstraintIsRefused) {
  // PlannerConfig::leave_out, the diagnosis of docs/plan-decisions.md "What the iterations are":
  // without the rows along the axle the crab slides its wheels sideways, while they still spin as
  // they roll (the spin rows stay).
  PlannerConfig c = fx().config;
  c.leave_out = {"side_slip"};
  const Eigen::VectorXd q0 = fx().start();
  const Plan plan =
      Planner(fx().model, fx().terrain.map, c).drive(q0, DriveGoal{q0[0] + 3.0, q0[1] + 2.0, 0.0});
  ASSERT_TRUE(plan.report.success) << plan.report.status;
  EXPECT_EQ(plan.left_out, std::vector<std::string>{"side_slip"});
  const Rolling rolling = rollingOf(plan);
  RecordProperty("side_slip_mps", std::to_string(rolling.side_slip));
  EXPECT_GT(rolling.side_slip, 0.05);  // the shipped plan: below 1e-3 (CrabDrive… above)
  EXPECT_LT(rolling.spin_error, 1e-3);
  c.leave_out = {"side_slip", "wheel_slip"};
  try {
    Planner(fx().model, fx().terrain.map, c);
    ADD_FAILURE() << "an unknown name was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("leave_out 'wheel_slip': not a constraint of the "
                                               "problem (expected one of wheel_contact, "));
  }
}

TEST(Planner, StabilityMarginHoldsAtEveryControlSample) {
  // A tight margin makes the constraint bite: the CoM must stay that far inside all along.
  PlannerConfig cfg = fx().config;
  cfg.limits.stability_margin_m = 1.2;
  Planner planner(fx().model, fx().terrain.map, cfg);
  const Eigen::VectorXd q0 = fx().start();
  const Plan plan = planner.drive(q0, DriveGoal{q0[0] + 3.0, q0[1] + 2.0, 0.0});
  ASSERT_TRUE(plan.report.success) << plan.report.status;
  double worst = 1e9;
  for (const auto& p : plan.reference.points())
    worst = std::min(worst, stabilityMargin(fx().model, p.q));
  RecordProperty("stability_margin_min_m", std::to_string(worst));
  EXPECT_GE(worst, cfg.limits.stability_margin_m - 1e-3);
}

TEST(Planner, BaseClearanceKeepsTheBodyUpAtEveryControlSample) {
  // The crab drive dips the base below where it starts (without the height cost that holds it);
  // a clearance just under the start's 0.86 m makes the row bite: every control sample's base at
  // least that high above the map.
  PlannerConfig cfg = fx().config;
  cfg.weights.base_height_drive = 0.0;
  const Eigen::VectorXd q0 = fx().start();
  const auto lowest = [&](double min_height) {
    cfg.limits.min_base_height_m = min_height;
    Planner planner(fx().model, fx().terrain.map, cfg);
    const Plan plan = planner.drive(q0, DriveGoal{q0[0] + 3.0, q0[1] + 2.0, 0.0});
    EXPECT_TRUE(plan.report.success) << plan.report.status;
    double z = 1e9;
    for (const auto& p : plan.reference.points())
      z = std::min(z, p.q[2] - fx().terrain.map.height(p.q[0], p.q[1]));
    return z;
  };
  const double without = lowest(0.0), with = lowest(0.84);
  RecordProperty("lowest_without_m", std::to_string(without));
  RecordProperty("lowest_with_m", std::to_string(with));
  ASSERT_LT(without, 0.84);  // otherwise the row would not bite and this test could not fail
  EXPECT_GE(with, 0.84 - 1e-3);
}

TEST(Planner, WarmStartFromAPreviousPlanConvergesInFewerIterations) {
  Planner planner(fx().model, fx().terrain.map, fx().config);
  const Eigen::VectorXd q0 = fx().start();
  const DriveGoal goal{q0[0] + 3.0, q0[1] + 2.0, 0.0};
  const Plan cold = planner.drive(q0, goal);
  const Plan warm = planner.drive(q0, goal, 0.01, &cold);
  ASSERT_TRUE(cold.report.success && warm.report.success) << warm.report.status;
  RecordProperty("cold_iterations", std::to_string(cold.report.iterations));
  RecordProperty("warm_iterations", std::to_string(warm.report.iterations));
  EXPECT_LT(warm.report.iterations, cold.report.iterations / 2);
  EXPECT_NEAR(warm.report.final_cost, cold.report.final_cost, 0.05 * cold.report.final_cost);
  EXPECT_FALSE(cold.warm_started);
  EXPECT_TRUE(warm.warm_started);
  // The same nodes and rows: the plan's multipliers start the solve too, straight into the
  // Newton phase.
  EXPECT_TRUE(warm.warm_multipliers);
  EXPECT_EQ(warm.report.phases.rfind("exact/mumps ", 0), 0u) << warm.report.phases;
}

TEST(Planner, AWarmPlanOfANeighbouringGoalIsResampledOntoThisDrivesDuration) {
  // 3 m / 2 m takes 10.8 s (11 intervals), 3.25 m / 2.25 m 11.9 s (12): the warm plan has other
  // nodes. Resampled and bent onto the goal it is used, and the solve does as well as a cold one.
  Planner planner(fx().model, fx().terrain.map, fx().config);
  const Eigen::VectorXd q0 = fx().start();
  const Plan near = planner.drive(q0, DriveGoal{q0[0] + 3.0, q0[1] + 2.0, 0.0});
  const DriveGoal goal{q0[0] + 3.25, q0[1] + 2.25, 0.0};
  const Plan cold = planner.drive(q0, goal);
  const Plan warm = planner.drive(q0, goal, 0.01, &near);
  ASSERT_TRUE(near.report.success && cold.report.success && warm.report.success)
      << warm.report.status;
  ASSERT_NE(near.x.cols(), cold.x.cols());
  EXPECT_TRUE(warm.warm_started);
  EXPECT_FALSE(warm.warm_multipliers);  // of other rows: the primal start alone
  EXPECT_EQ(warm.x.cols(), cold.x.cols());
  RecordProperty("cold_iterations", std::to_string(cold.report.iterations));
  RecordProperty("warm_iterations", std::to_string(warm.report.iterations));
  RecordProperty("cold_cost", std::to_string(cold.report.final_cost));
  RecordProperty("warm_cost", std::to_string(warm.report.final_cost));
  // No worse than the cold solve. Fewer iterations over a family of goals, not at every one
  // (BM_ReplanDriveFamilyWarm: median 116 against 173 cold; docs/plan-decisions.md), so not
  // asserted here.
  EXPECT_LT(warm.report.final_cost, 1.02 * cold.report.final_cost);
  const Eigen::VectorXd end = warm.reference.points().back().q;
  EXPECT_NEAR(end[0], goal.x, 0.02);
  EXPECT_NEAR(end[1], goal.y, 0.02);
  Plan wrong = near;  // another model's coordinates: not used
  wrong.x.conservativeResize(wrong.x.rows() - 1, Eigen::NoChange);
  wrong.xd.conservativeResize(wrong.xd.rows() - 1, Eigen::NoChange);
  EXPECT_FALSE(planner.drive(q0, goal, 0.01, &wrong).warm_started);
}

TEST(Planner, AWarmStepPlanOfAnotherTurnIsBentOntoThisTurn) {
  // The same gait, so the same nodes: the 20° plan's base path bent onto 25°.
  Planner planner(fx().model, fx().terrain.map, fx().config);
  const Eigen::VectorXd q0 = fx().start();
  const Plan near = planner.step(q0, shortStepTurn());
  StepGoal goal = shortStepTurn();
  goal.turn = 25.0 * M_PI / 180.0;
  const Plan cold = planner.step(q0, goal);
  const Plan warm = planner.step(q0, goal, 0.01, &near);
  ASSERT_TRUE(near.report.success && cold.report.success && warm.report.success)
      << warm.report.status;
  ASSERT_EQ(near.x.cols(), warm.x.cols());
  EXPECT_TRUE(warm.warm_started);
  EXPECT_TRUE(warm.warm_multipliers);  // the same rows: a primal-dual start
  EXPECT_EQ(warm.report.phases.rfind("exact/mumps ", 0), 0u) << warm.report.phases;
  EXPECT_EQ(warm.report.newton_iterations, warm.report.iterations);
  // 10 against 16 when this was written; 12 against 125 when cold solves began with the
  // limited-memory method (BM_ReplanStepTurnFamilyWarm: docs/plan-decisions.md).
  EXPECT_LT(warm.report.iterations, cold.report.iterations);
  RecordProperty("cold_iterations", std::to_string(cold.report.iterations));
  RecordProperty("warm_iterations", std::to_string(warm.report.iterations));
  RecordProperty("cold_cost", std::to_string(cold.report.final_cost));
  RecordProperty("warm_cost", std::to_string(warm.report.final_cost));
  EXPECT_LT(warm.report.final_cost,
            1.02 * cold.report.final_cost);  // fewer iterations: BM_ReplanStepTurnFamilyWarm
  // The first guess itself (no iteration): the 20° plan's heading plus 5° along a smoothstep.
  PlannerConfig none = fx().config;
  none.ipopt.max_iter = 0;
  const Plan guess = Planner(fx().model, fx().terrain.map, none).step(q0, goal, 0.01, &near);
  const int n = static_cast<int>(near.x.cols());
  const double extra = goal.turn - near.x(5, n - 1);
  ASSERT_NEAR(extra, 5.0 * M_PI / 180.0, 1e-9);
  for (int k : {n / 4, n / 2, 3 * n / 4}) {
    const double s = static_cast<double>(k) / (n - 1);
    EXPECT_NEAR(guess.x(5, k), near.x(5, k) + s * s * (3 - 2 * s) * extra, 1e-9) << "node " << k;
  }
}

TEST(Planner, AColdSolveCanStartFromTheQpAtItsStraightLineGuess) {
  PlannerConfig c = fx().config;
  ASSERT_EQ(c.transcription.first_guess_qp_steps.drive,
            0);  // off in planner.yaml (docs/plan-decisions.md)
  c.transcription.first_guess_qp_steps.drive = 2;
  Planner planner(fx().model, fx().terrain.map, c);
  const Eigen::VectorXd q0 = fx().start();
  const DriveGoal goal{q0[0] + 3.0, q0[1] + 2.0, 0.0};
  const Plan plan = planner.drive(q0, goal);
  ASSERT_TRUE(plan.report.success) << plan.report.status;
  EXPECT_EQ(plan.first_guess.qp_steps, 2);
  EXPECT_GT(plan.first_guess.qp_iterations, 2);
  EXPECT_GT(plan.first_guess.seconds, 0.0);
  EXPECT_GE(plan.report.solve_time_s, plan.first_guess.seconds);  // the whole solve
  RecordProperty("iterations", std::to_string(plan.report.iterations));
  RecordProperty("qp_iterations", std::to_string(plan.first_guess.qp_iterations));
  const Plan off = Planner(fx().model, fx().terrain.map, fx().config).drive(q0, goal);
  EXPECT_EQ(off.first_guess.qp_steps, 0);
  EXPECT_LT(plan.report.final_cost,
            1.02 * off.report.final_cost);  // 0.734 against 0.795 when this was written
  const Plan warm = planner.drive(q0, goal, 0.01, &plan);  // a warm plan is its own first guess
  EXPECT_TRUE(warm.warm_started);
  EXPECT_EQ(warm.first_guess.qp_steps, 0);
}

TEST(Planner, AStepSolveStartsFromItsQpFirstGuesssMultipliersAndReachesTheSamePlan) {
  // planner.yaml transcription.first_guess_qp_multipliers: the solve after the QP steps starts
  // from the last QP's multipliers (a primal-dual start). The same optimum as from the QP's
  // primal solution alone. Fewer iterations over the full step turns (BM_PlanStepTurnFamily: a
  // median of 19 against 26, docs/plan-decisions.md), not on every problem (this short one: 17
  // against 16 when this was written), so not asserted here.
  PlannerConfig primal = fx().config;
  ASSERT_TRUE(primal.transcription.first_guess_qp_multipliers.has_value());
  ASSERT_GT(primal.transcription.first_guess_qp_steps.step, 0);
  primal.transcription.first_guess_qp_multipliers.reset();
  const Eigen::VectorXd q0 = fx().start();
  const Plan with = Planner(fx().model, fx().terrain.map, fx().config).step(q0, shortStepTurn());
  const Plan without = Planner(fx().model, fx().terrain.map, primal).step(q0, shortStepTurn());
  ASSERT_TRUE(with.report.success && without.report.success)
      << with.report.status << ", " << without.report.status;
  EXPECT_TRUE(with.first_guess.multipliers);
  EXPECT_FALSE(without.first_guess.multipliers);
  EXPECT_EQ(with.first_guess.qp_steps, primal.transcription.first_guess_qp_steps.step);
  RecordProperty("iterations_with", std::to_string(with.report.iterations));
  RecordProperty("iterations_without", std::to_string(without.report.iterations));
  RecordProperty("cost_with", std::to_string(with.report.final_cost));
  RecordProperty("cost_without", std::to_string(without.report.final_cost));
  EXPECT_NEAR(with.report.final_cost, without.report.final_cost, 0.005 * without.report.final_cost);
  EXPECT_LT(with.report.max_constraint_violation, 1e-5);
  // A warm plan's own multipliers come first: the QP steps are not taken then.
  const Plan warm =
      Planner(fx().model, fx().terrain.map, fx().config).step(q0, shortStepTurn(), 0.01, &with);
  EXPECT_TRUE(warm.warm_multipliers);
  EXPECT_EQ(warm.first_guess.qp_steps, 0);
  EXPECT_FALSE(warm.first_guess.multipliers);
}

TEST(Planner, TheDrivesLocalQpHasItsPlanAsItsSolution) {
  // The floor under the planner's speed (docs/plan-decisions.md "How fast Ipopt can be here") is
  // only that if the QP is the plan's: its solution must be the plan, reached from the plan's first
  // guess.
  Planner planner(fx().model, fx().terrain.map, fx().config);
  const Eigen::VectorXd q0 = fx().start();
  const DriveGoal goal{q0[0] + 3.0, q0[1] + 2.0, 0.0};
  const Plan plan = planner.drive(q0, goal);
  ASSERT_TRUE(plan.report.success) << plan.report.status;
  const nlp::IpoptOptions o = nlp::forQuadraticProblem(fx().config.ipoptFor(false));
  const PlannerDiagnostics::LocalQpSolve qp =
      PlannerDiagnostics(planner).localQp(q0, goal, plan, o);
  ASSERT_TRUE(qp.report.success) << qp.report.status;
  RecordProperty("plan_iterations", std::to_string(plan.report.iterations));
  RecordProperty("qp_iterations", std::to_string(qp.report.iterations));
  RecordProperty("qp_cost", std::to_string(qp.report.final_cost));
  RecordProperty("plan_cost", std::to_string(plan.report.final_cost));
  // The plan is feasible for the QP and the QP is convex: no better than the plan's cost by more
  // than the plan's own distance from optimality (Ipopt stopped it at an acceptable level).
  EXPECT_LE(qp.report.final_cost, plan.report.final_cost + 1e-6);
  EXPECT_GT(qp.report.final_cost, 0.99 * plan.report.final_cost);
  EXPECT_LT((qp.x.topRows(2) - plan.x.topRows(2)).cwiseAbs().maxCoeff(),
            0.01);  // base x, y at every node
  EXPECT_LT((qp.x - plan.x).cwiseAbs().maxCoeff(), 0.05);
  // Not asserted: which takes fewer iterations. With the exact Hessian from the start the NLP
  // takes about as many as its QP (13 and 13 when this was written; 174 and 14 before).
  Plan other = plan;
  other.x.conservativeResize(Eigen::NoChange, other.x.cols() - 1);
  EXPECT_THROW(PlannerDiagnostics(planner).localQp(q0, goal, other, o), std::invalid_argument);
}

/// Two solves of one drive reached the same optimum: the base's paths within 2 cm at every sample.
void expectTheSameBasePath(const Plan& a, const Plan& b) {
  ASSERT_EQ(a.reference.points().size(), b.reference.points().size());
  double apart = 0.0;
  for (std::size_t i = 0; i < a.reference.points().size(); ++i)
    apart = std::max(
        apart, (a.reference.points()[i].q.head<2>() - b.reference.points()[i].q.head<2>()).norm());
  ::testing::Test::RecordProperty("base_paths_apart_m", std::to_string(apart));
  EXPECT_LT(apart, 0.02);
}

/// The crab drive (3 m forward, 2 m left) planned with each of two configurations.
std::pair<Plan, Plan> crabDriveTwice(const PlannerConfig& first, const PlannerConfig& second) {
  const Eigen::VectorXd q0 = fx().start();
  const DriveGoal goal{q0[0] + 3.0, q0[1] + 2.0, 0.0};
  return {Planner(fx().model, fx().terrain.map, first).drive(q0, goal),
          Planner(fx().model, fx().terrain.map, second).drive(q0, goal)};
}

TEST(Planner, BothWaysOfSolvingWithTheLowRankHessianReachTheSameDrive) {
  // ipopt.drive.limited_memory_aug_solver: the L-BFGS term inside one KKT matrix ("extended", the
  // drive's) or as a Sherman–Morrison correction (Ipopt's default): the same step computed two
  // ways, so the same optimum; the iterates differ by round-off, and so do the counts.
  PlannerConfig ext = limitedMemoryDrive();
  PlannerConfig sm = ext;
  sm.ipopt.drive.limited_memory_aug_solver = "sherman-morrison";
  const auto [a, b] = crabDriveTwice(ext, sm);
  ASSERT_TRUE(a.report.success && b.report.success) << a.report.status << ", " << b.report.status;
  RecordProperty("extended_iterations", std::to_string(a.report.iterations));
  RecordProperty("sherman_morrison_iterations", std::to_string(b.report.iterations));
  EXPECT_NEAR(a.report.final_cost, b.report.final_cost, 0.005 * b.report.final_cost);
  expectTheSameBasePath(a, b);
}

TEST(Planner, OurNormalEquationsSolverReachesTheDriveMumpsReaches) {
  // The same Newton steps with another factorization of the same K (normal_equations.hpp): the
  // same optimum; the iterates differ by round-off. The limited-memory solves alone: the Newton
  // finish factors with MUMPS whichever solver came before it.
  PlannerConfig mumps = limitedMemoryDrive();
  mumps.ipopt.drive.newton_after = 0;
  PlannerConfig ours = mumps;
  ours.ipopt.drive.limited_memory_aug_solver = "sherman-morrison";
  ours.ipopt.drive.linear_solver = "normal-equations";
  const auto [a, b] = crabDriveTwice(mumps, ours);
  ASSERT_TRUE(a.report.success && b.report.success) << a.report.status << ", " << b.report.status;
  EXPECT_EQ(b.report.linear_solver, "normal-equations");
  EXPECT_GT(b.report.kkt.factorizations, 0);
  EXPECT_EQ(b.report.kkt.wrong_inertia, 0);  // a limited-memory Hessian's D is positive
  EXPECT_GT(b.report.linear_solver_s, 0.0);
  EXPECT_LT(b.report.linear_solver_s + b.report.evaluation_time_s, b.report.solve_time_s);
  RecordProperty("mumps_iterations", std::to_string(a.report.iterations));
  RecordProperty("normal_equations_iterations", std::to_string(b.report.iterations));
  RecordProperty("linear_solver_share",
                 std::to_string(b.report.linear_solver_s / b.report.solve_time_s));
  EXPECT_NEAR(a.report.final_cost, b.report.final_cost, 0.005 * a.report.final_cost);
  expectTheSameBasePath(a, b);
}

TEST(Planner, TheNewtonFinishReachesTheDriveTheExactHessianReaches) {
  // ipopt.drive.newton_after: the exact Hessian from the limited-memory iterate on. The optimum
  // the exact Hessian reaches from the start (planner.yaml's): base paths within 2 cm, as good a
  // cost; and in fewer iterations than the limited-memory method alone, which stops at an
  // acceptable level short of it (1.3 % dearer, 10 cm away, when this was written).
  PlannerConfig limited = limitedMemoryDrive();
  limited.ipopt.drive.newton_after = 0;
  const auto [finished, alone] = crabDriveTwice(limitedMemoryDrive(), limited);
  const auto [exact, same] = crabDriveTwice(fx().config, fx().config);
  ASSERT_TRUE(finished.report.success && alone.report.success && exact.report.success)
      << finished.report.phases << ", " << alone.report.status << ", " << exact.report.status;
  RecordProperty("newton_finish_iterations", std::to_string(finished.report.iterations));
  RecordProperty("newton_iterations", std::to_string(finished.report.newton_iterations));
  RecordProperty("limited_memory_iterations", std::to_string(alone.report.iterations));
  RecordProperty("exact_iterations", std::to_string(exact.report.iterations));
  EXPECT_GT(finished.report.newton_iterations, 0) << finished.report.phases;
  EXPECT_LT(finished.report.newton_iterations, finished.report.iterations)
      << finished.report.phases;
  EXPECT_EQ(alone.report.newton_iterations, 0);
  EXPECT_LT(finished.report.iterations, alone.report.iterations);
  EXPECT_LT(finished.report.final_cost, 1.005 * exact.report.final_cost);
  EXPECT_LT(finished.report.final_cost, alone.report.final_cost);
  EXPECT_LT(finished.report.max_constraint_violation, 1e-5);
  expectTheSameBasePath(finished, exact);
  // One solve is one computation: the same configuration, the same plan.
  EXPECT_EQ(exact.report.iterations, same.report.iterations);
  EXPECT_EQ(exact.x, same.x);
}

TEST(Planner, TheDrivesLighterHessianReachesTheSamePlan) {
  // planner.yaml ipopt.drive: hessian_without [support_polygon, self_collision] (inactive in
  // drives; the support polygon's curvature makes the KKT matrix dense): the plan the whole
  // Hessian reaches.
  PlannerConfig whole = fx().config;
  ASSERT_EQ(whole.ipoptFor(false).hessian_without,
            (std::vector<std::string>{"support_polygon", "self_collision"}));
  whole.ipopt.drive.hessian_without = std::vector<std::string>{};
  const auto [without, with] = crabDriveTwice(fx().config, whole);
  ASSERT_TRUE(without.report.success && with.report.success)
      << without.report.status << ", " << with.report.status;
  RecordProperty("iterations_without", std::to_string(without.report.iterations));
  RecordProperty("iterations_with", std::to_string(with.report.iterations));
  RecordProperty("solve_time_without_s", std::to_string(without.report.solve_time_s));
  RecordProperty("solve_time_with_s", std::to_string(with.report.solve_time_s));
  EXPECT_NEAR(without.report.final_cost, with.report.final_cost, 0.005 * with.report.final_cost);
  expectTheSameBasePath(without, with);
}

TEST(Planner, TheCarriedInertiaCorrectionSparesIpoptsTrialsAndReachesTheSameDrive) {
  // planner.yaml ipopt.drive.newton_regularization.carry_until: the crab's first Newton steps
  // each need δ_x. Without the carry Ipopt tries each without δ first (a factorization thrown
  // away); with it, at the first step it carries into, Ipopt's own part is 0. The same plan.
  PlannerConfig plain = fx().config;
  ASSERT_GT(plain.ipoptFor(false).hessian_regularization_carry_until, 0.0);
  plain.ipopt.drive.newton_regularization.carry_until = 0.0;
  const Eigen::VectorXd q0 = fx().start();
  const DriveGoal goal{q0[0] + 3.0, q0[1] + 2.0, 0.0};
  const auto drive = [&](const PlannerConfig& c, std::vector<nlp::Progress>& seen) {
    Planner p(fx().model, fx().terrain.map, c);
    p.onProgress([&](const nlp::Progress& q) { seen.push_back(q); });
    return p.drive(q0, goal);
  };
  std::vector<nlp::Progress> without_seen, with_seen;
  const Plan without = drive(plain, without_seen), with = drive(fx().config, with_seen);
  ASSERT_TRUE(without.report.success && with.report.success)
      << without.report.status << ", " << with.report.status;
  size_t first = 0;
  for (size_t i = 1; i < with_seen.size() && first == 0; ++i)
    if (with_seen[i].carried > 0.0) first = i;
  ASSERT_GT(first, 0u) << "nothing carried";
  ASSERT_LT(first, without_seen.size());
  EXPECT_GT(without_seen[first].regularization, 0.0)
      << "Ipopt alone needed no δ for step " << first;
  EXPECT_EQ(with_seen[first].regularization, with_seen[first].carried)
      << "Ipopt still added its own at step " << first;
  RecordProperty("iterations_without", std::to_string(without.report.iterations));
  RecordProperty("iterations_with", std::to_string(with.report.iterations));
  EXPECT_NEAR(without.report.final_cost, with.report.final_cost, 0.005 * with.report.final_cost);
  expectTheSameBasePath(without, with);
}

TEST(Planner, SelfCollisionConstraintKeepsTheShovelOffTheFrontLeg) {
  // The terminal posture cost aims the arm at a posture that puts the shovel into the right front
  // leg (FCL: overlapping). With the constraint the plan stops short, d_min away at every control
  // sample; without it the plan goes there.
  const model::Model& m = fx().model;
  const Eigen::VectorXd q0 = fx().start();
  DriveGoal goal{q0[0] + 1.0, q0[1], 0.0, 8.0};
  goal.end_posture = m.nominalConfiguration();
  const std::pair<const char*, double> bent[] = {
      {"BOOM", -0.41}, {"DIPPER", 2.27}, {"TELE", 0.61}, {"EE_PITCH", 1.90}};
  for (const auto& [name, value] : bent) goal.end_posture[m.joint(m.jointId(name)).q_index] = value;
  {
    Plan target;  // the goal posture alone, as a one-sample plan
    std::vector<interface::ReferencePoint> one(1, interface::ReferencePoint(m));
    one[0].q = goal.end_posture;
    target.reference = interface::Reference(0.0, 0.01, std::move(one));
    ASSERT_LT(closestApproach(target), 0.0) << "the goal posture is meant to collide";
  }
  const Plan with = Planner(m, fx().terrain.map, fx().config).drive(q0, goal);
  PlannerConfig off = fx().config;
  off.limits.self_collision_constraint = false;
  const Plan without = Planner(m, fx().terrain.map, off).drive(q0, goal);
  ASSERT_TRUE(with.report.success) << with.report.status;
  ASSERT_TRUE(without.report.success) << without.report.status;
  const double a = closestApproach(with), b = closestApproach(without);
  RecordProperty("closest_with_m", std::to_string(a));
  RecordProperty("closest_without_m", std::to_string(b));
  RecordProperty("solve_time_with_s", std::to_string(with.report.solve_time_s));
  RecordProperty("solve_time_without_s", std::to_string(without.report.solve_time_s));
  EXPECT_GE(a, fx().config.limits.self_collision_min_distance_m - 1e-3);
  EXPECT_LT(b, fx().config.limits.self_collision_min_distance_m);
}

double maxPairSpeedDifference(const model::Model& m, const Plan& plan) {
  const auto rate = [&](const interface::ReferencePoint& p, const char* leg) {
    return p.u[m.joint(m.jointId(std::string(leg) + "_WHEEL")).u_index];
  };
  double worst = 0.0;
  for (const auto& p : plan.reference.points())
    worst = std::max(
        {worst, std::abs(rate(p, "LF") - rate(p, "RF")), std::abs(rate(p, "LH") - rate(p, "RH"))});
  return worst * fx().model.wheelRadius();
}

TEST(Planner, WheelSpeedDifferenceCostCutsThePairsDifferenceFiveFold) {
  // Fig. 2 of the paper: without the cost the paired wheels run at very different speeds.
  const Eigen::VectorXd q0 = fx().start();
  const DriveGoal goal{q0[0] + 3.0, q0[1] + 2.0, 0.0};
  PlannerConfig off = fx().config;
  off.weights.wheel_speed_difference = 0.0;
  const Plan with = Planner(fx().model, fx().terrain.map, fx().config).drive(q0, goal);
  const Plan without = Planner(fx().model, fx().terrain.map, off).drive(q0, goal);
  ASSERT_TRUE(with.report.success && without.report.success);
  const double a = maxPairSpeedDifference(fx().model, with),
               b = maxPairSpeedDifference(fx().model, without);
  RecordProperty("max_pair_difference_with_mps", std::to_string(a));
  RecordProperty("max_pair_difference_without_mps", std::to_string(b));
  EXPECT_GE(b, 5.0 * a) << "with " << a << " m/s, without " << b << " m/s";
}

}  // namespace
}  // namespace walkex::plan

namespace walkex::plan {
namespace {

TEST(Planner, StepTurn30ConvergesWithTheSwingClearAndTheCoMInsideTheStanceTriangle) {
  PlannerConfig cfg = fx().config;
  cfg.ipopt.max_iter = 2000;
  Planner planner(fx().model, fx().terrain.map, cfg);
  const Eigen::VectorXd q0 = fx().start();
  StepGoal goal;
  goal.turn = 30.0 * M_PI / 180.0;
  const Plan plan = planner.step(q0, goal);
  RecordProperty("solve_time_s", std::to_string(plan.report.solve_time_s));
  RecordProperty("iterations", std::to_string(plan.report.iterations));
  ASSERT_TRUE(plan.report.success) << plan.report.status << " after " << plan.report.iterations
                                   << ", violation " << plan.report.max_constraint_violation;
  const model::Model& m = fx().model;
  model::Data data(m);
  const auto& pts = plan.reference.points();
  // Each wheel's height above the map relative to where it stood (tyre deflection and sinkage
  // stay); in the inner part of a swing at least the clearance — from the first constraint point
  // swing_clearance_inset into it (the points are 1 / (intervals_per_s · points_per_interval)
  // apart).
  const auto hubZ = [&](const interface::ReferencePoint& p, int l) {
    model::forwardKinematics(m, data, p.q);
    return data.p_frame[m.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER")].z();
  };
  std::array<double, 4> z0{};
  for (int l = 0; l < 4; ++l) z0[l] = hubZ(pts.front(), l);
  int swing_samples = 0;
  double clearance_min = 1e9;
  const size_t inset = static_cast<size_t>(std::ceil(
      100.0 * (cfg.limits.swing_clearance_inset_s +
               1.0 / (cfg.transcription.intervals_per_s * cfg.transcription.points_per_interval))));
  for (size_t i = 0; i < pts.size(); ++i)
    for (int l = 0; l < 4; ++l) {
      if (pts[i].stance[l]) continue;
      ++swing_samples;
      if (i < inset || i + inset >= pts.size() || pts[i - inset].stance[l] ||
          pts[i + inset].stance[l])
        continue;
      clearance_min = std::min(clearance_min, hubZ(pts[i], l) - z0[l]);
    }
  EXPECT_GE(clearance_min, goal.clearance - 1e-3);
  // Static stability on the legs in stance (a triangle while one swings), every control sample.
  double margin_min = 1e9;
  for (const auto& p : pts) margin_min = std::min(margin_min, stabilityMargin(m, p.q, p.stance));
  RecordProperty("stability_margin_min_m", std::to_string(margin_min));
  EXPECT_GE(margin_min, cfg.limits.stability_margin_m - 1e-3);
  EXPECT_GT(swing_samples, 4 * 200);  // four swings of 2.5 s at 100 Hz
  RecordProperty("swing_height_min_m", std::to_string(clearance_min));
  const Eigen::VectorXd& qN = pts.back().q;
  const Eigen::Matrix3d RN = Eigen::Quaterniond(qN[6], qN[3], qN[4], qN[5]).toRotationMatrix();
  EXPECT_NEAR(std::atan2(RN(1, 0), RN(0, 0)), goal.turn, 1.0 * M_PI / 180.0);
  EXPECT_LT(std::hypot(qN[0] - q0[0], qN[1] - q0[1]), 0.02);
}

/// Σ over the control samples of the stance wheels' rolling distance |ω| r dt, and the base's
/// largest height change from its start.
std::pair<double, double> rollingAndHeightChange(const Plan& plan, double wheel_radius) {
  const model::Model& m = fx().model;
  const auto& pts = plan.reference.points();
  double rolled = 0.0, dz = 0.0;
  for (const auto& p : pts) {
    for (int l = 0; l < 4; ++l)
      if (p.stance[l])
        rolled +=
            std::abs(
                p.u[m.joint(m.jointId(std::string(interface::kLegNames[l]) + "_WHEEL")).u_index]) *
            wheel_radius * plan.reference.period();
    dz = std::max(dz, std::abs(p.q[2] - pts.front().q[2]));
  }
  return {rolled, dz};
}

TEST(Planner, TheSteppingCostsCutTheStanceWheelsRollingAndHoldTheBodysHeight) {
  const Eigen::VectorXd q0 = fx().start();
  PlannerConfig off = fx().config, on = off;
  off.weights.wheel_rolling_step = off.weights.base_height_step = 0.0;
  // Height weight 30: at 10, the weight this test had before the constraints were at nodes and
  // midpoints, the change went 0.117 → 0.085 m, at 30 → 0.047 m (planner.yaml: off, 0).
  on.weights.wheel_rolling_step = 3.0, on.weights.base_height_step = 30.0;
  const Plan a = Planner(fx().model, fx().terrain.map, off).step(q0, shortStepTurn());
  const Plan b = Planner(fx().model, fx().terrain.map, on).step(q0, shortStepTurn());
  ASSERT_TRUE(a.report.success && b.report.success);
  const auto [rolled_off, dz_off] = rollingAndHeightChange(a, fx().model.wheelRadius());
  const auto [rolled, dz] = rollingAndHeightChange(b, fx().model.wheelRadius());
  RecordProperty("stance_rolling_off_m", std::to_string(rolled_off));
  RecordProperty("stance_rolling_with_costs_m", std::to_string(rolled));
  RecordProperty("height_change_off_m", std::to_string(dz_off));
  RecordProperty("height_change_with_costs_m", std::to_string(dz));
  EXPECT_LT(rolled, 0.5 * rolled_off) << rolled << " m against " << rolled_off << " m";
  EXPECT_LT(dz, 0.5 * dz_off) << dz << " m against " << dz_off << " m";
  // Each is there only when asked for, by name, in the plan's cost breakdown.
  const auto has = [](const Plan& p, const char* name) {
    return std::any_of(p.costs.begin(), p.costs.end(),
                       [&](const auto& e) { return e.first == name; });
  };
  EXPECT_FALSE(has(a, "wheel_rolling") || has(a, "base_height"));
  EXPECT_TRUE(has(b, "wheel_rolling") && has(b, "base_height"));
}

}  // namespace
}  // namespace walkex::plan
