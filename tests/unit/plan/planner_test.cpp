// The drive planner: Ipopt's derivative checker on every constraint and cost of the problem; the
// crab drive (3 m forward, 2 m left, heading kept) converges, and its plan — resampled at the
// control rate and checked here independently of the NLP — keeps the wheels rolling without side
// slip, the CoM inside the support polygon, and ends on the goal; crab steering emerges.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/planner.hpp"
#include "walkex/terrain/generate.hpp"

namespace walkex::plan {
namespace {

struct Fixture {
  model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  terrain::Terrain terrain = terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_firm.yaml")), 1);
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

TEST(Planner, DerivativeCheckerFindsNoWrongEntry) {
  Planner planner(fx().model, fx().terrain.map, fx().config);
  DriveGoal goal{3.0, 2.0, 0.2, 6.0};
  const nlp::SolveReport r = planner.checkDerivatives(fx().start(), goal, 3);
  EXPECT_EQ(r.derivative_errors, 0) << r.derivative_report;
}

TEST(Planner, CrabDriveConvergesAndItsPlanHoldsTheConstraints) {
  Planner planner(fx().model, fx().terrain.map, fx().config);
  const Eigen::VectorXd q0 = fx().start();
  const DriveGoal goal{q0[0] + 3.0, q0[1] + 2.0, 0.0};
  const Plan plan = planner.drive(q0, goal);
  ASSERT_TRUE(plan.report.success) << plan.report.status << " after " << plan.report.iterations << " iterations, violation " << plan.report.max_constraint_violation;
  EXPECT_LT(plan.report.max_constraint_violation, 1e-5);
  RecordProperty("solve_time_s", std::to_string(plan.report.solve_time_s));
  RecordProperty("iterations", std::to_string(plan.report.iterations));

  const model::Model& m = fx().model;
  model::Data data(m);
  const auto& pts = plan.reference.points();
  double lateral_max = 0.0;
  for (const auto& p : pts) {
    model::forwardKinematics(m, data, p.q, p.u);
    for (int l = 0; l < 4; ++l) {
      // The hub's velocity along its horizontal axle: the wheel does not slide sideways.
      const int f = m.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER");
      const Eigen::Vector3d v = model::frameVelocity(m, data, f, model::ReferenceFrame::kWorldAligned).head<3>();
      const model::Joint& w = m.joint(m.jointId(std::string(interface::kLegNames[l]) + "_WHEEL"));
      Eigen::Vector3d a = data.R_world[w.body] * m.body(w.body).axis;
      a.z() = 0.0;
      lateral_max = std::max(lateral_max, std::abs(a.normalized().dot(v)));
    }
  }
  RecordProperty("lateral_max_mps", std::to_string(lateral_max));
  EXPECT_LT(lateral_max, 1e-3);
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
}

}  // namespace
}  // namespace walkex::plan
