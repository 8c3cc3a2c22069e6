// Preconditions at the public entry points hold in the build people use (Release, NDEBUG): a
// wrong call throws walkex::PreconditionError naming the function and the values, where an
// assert would have vanished and let the call write out of bounds.
#include <gtest/gtest.h>

#include <string>

#include "walkex/common/check.hpp"
#include "walkex/control/controller_config.hpp"
#include "walkex/control/hqp/hierarchical_qp.hpp"
#include "walkex/control/wbc/whole_body_controller.hpp"
#include "walkex/control/wheel_speed_controller.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/planner.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/terrain/height_field.hpp"
#include "walkex/terrain/terrain_spec.hpp"
#include "walkex/twin/twin_interface.hpp"
#include "walkex/twin/wheel_soil_contact.hpp"

namespace walkex {
namespace {

const model::Model& heap() {
  static const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  static const model::Model m = model::loadModel(model::defaultUrdfPath(), machine);
  return m;
}

/// The message of the PreconditionError `f` throws ("" when it throws none).
template <class F>
std::string preconditionMessage(F&& f) {
  try {
    f();
  } catch (const PreconditionError& e) {
    return e.what();
  }
  return "";
}

TEST(Preconditions, HoldWithoutAsserts) {
#ifdef NDEBUG
  SUCCEED() << "NDEBUG is defined: the checks below are the Release build's";
#endif
  EXPECT_EQ(preconditionMessage([] { WALKEX_CHECK_SIZE(3, 3); }), "");
  const std::string m = preconditionMessage([] { WALKEX_CHECK_SIZE(2 + 3, 7); });
  EXPECT_NE(m.find("2 + 3 is 5, expected 7 = 7"), std::string::npos) << m;
}

TEST(Preconditions, ModelKinematicsRefusesAWrongSizedConfiguration) {
  const model::Model& m = heap();
  model::Data data(m);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq() - 1);
  const std::string msg = preconditionMessage([&] { model::forwardKinematics(m, data, q); });
  EXPECT_NE(msg.find("forwardKinematics: q.size() is " + std::to_string(m.nq() - 1)),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("model.nq() = " + std::to_string(m.nq())), std::string::npos) << msg;
}

TEST(Preconditions, ModelAlgorithmsRefuseADataWithoutKinematicsAndAFrameOutOfRange) {
  const model::Model& m = heap();
  model::Data data(m);
  EXPECT_NE(preconditionMessage([&] { model::massMatrix(m, data); }).find("massMatrix"),
            std::string::npos);
  model::forwardKinematics(m, data, m.nominalConfiguration());
  model::Matrix6Xd J(6, m.nu());
  const std::string msg = preconditionMessage(
      [&] { model::frameJacobian(m, data, m.nFrames(), model::ReferenceFrame::kWorldAligned, J); });
  EXPECT_NE(msg.find("frame " + std::to_string(m.nFrames())), std::string::npos) << msg;
}

TEST(Preconditions, HierarchicalQpRefusesRowsBeyondItsCapacityAndWrongWidths) {
  control::HierarchicalQp hqp(3, 1, 2, 2);
  hqp.beginLevel();
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  const std::string over =
      preconditionMessage([&] { hqp.addEquality(A, Eigen::VectorXd::Zero(3)); });
  EXPECT_NE(over.find("exceed the capacity of 2"), std::string::npos) << over;
  const std::string wide = preconditionMessage(
      [&] { hqp.addEquality(Eigen::MatrixXd::Identity(1, 4), Eigen::VectorXd::Zero(1)); });
  EXPECT_NE(wide.find("A.cols() is 4, expected n_ = 3"), std::string::npos) << wide;
  EXPECT_NE(preconditionMessage([&] { hqp.beginLevel(); }).find("sized for 1 levels"),
            std::string::npos);
}

TEST(Preconditions, WholeBodyControllerRefusesAWrongSizedState) {
  const model::Model& m = heap();
  const control::ControllerConfig config =
      control::loadControllerConfig(control::defaultControllerPath());
  control::WholeBodyController wbc(m, config);
  interface::ReferencePoint ref(m);
  ref.q = m.nominalConfiguration();
  std::array<Eigen::Vector3d, interface::kLegs> normals;
  normals.fill(Eigen::Vector3d::UnitZ());
  const Eigen::VectorXd u_short = Eigen::VectorXd::Zero(m.nu() - 2);
  const std::string msg =
      preconditionMessage([&] { wbc.update(m.nominalConfiguration(), u_short, ref, normals); });
  EXPECT_NE(msg.find("update: u.size() is " + std::to_string(m.nu() - 2)), std::string::npos)
      << msg;
}

TEST(Preconditions, TheWheelSpeedLoopRefusesGainsWithoutTheModelsRadius) {
  control::WheelSpeedGains g;  // no radius: it is the model's, never a default
  EXPECT_NE(preconditionMessage([&] { control::WheelSpeedController c(g); }).find("wheel radius"),
            std::string::npos);
  g.radius = heap().wheelRadius();
  EXPECT_EQ(preconditionMessage([&] { control::WheelSpeedController c(g); }), "");
}

TEST(Preconditions, TheWbcsCapacityIsTheSumOfItsTasks) {
  // Every task's most rows: the solver never needs more, and a task added to the table brings
  // its rows with it.
  const model::Model& m = heap();
  EXPECT_EQ(control::WholeBodyController::equalityCapacity(m),
            6 + 2 * 4 + 12 + 3 + 3 + 4 + 8 + 6 + 12 + m.nu() + 12);
  int torque = 0;
  for (const model::Joint& j : m.joints()) torque += j.mode == model::ActuationMode::kTorque;
  EXPECT_EQ(control::WholeBodyController::inequalityCapacity(m), torque + 20 + m.nJoints());
}

TEST(Preconditions, TerrainRefusesADegenerateGridAndSpec) {
  EXPECT_NE(preconditionMessage([] {
              terrain::HeightField f(0.0, 0.0, 0.0, 10, 10);
            }).find("resolution > 0"),
            std::string::npos);
  EXPECT_NE(preconditionMessage([] {
              terrain::HeightField f(NAN, 0.0, 0.1, 10, 10);
            }).find("finite origin"),
            std::string::npos);
  terrain::TerrainSpec spec;  // built in code, never read: the reader's checks did not run
  spec.resolution = -0.1;
  EXPECT_NE(preconditionMessage([&] { terrain::generate(spec, 1); }).find("resolution"),
            std::string::npos);
  spec.resolution = 0.5;
  EXPECT_EQ(preconditionMessage([&] { terrain::generate(spec, 1); }), "");
}

TEST(Preconditions, TheTwinRefusesAWrongSizedStateOrCommandAndAWheelWithoutSize) {
  const model::Model& m = heap();
  terrain::TerrainSpec spec;
  spec.resolution = 0.5;
  const terrain::Terrain t = terrain::generate(spec, 1);
  const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  twin::TwinInterface twin(m, machine, t, twin::TwinOptions{});
  const Eigen::VectorXd q = m.nominalConfiguration(), u = Eigen::VectorXd::Zero(m.nu());
  EXPECT_NE(preconditionMessage([&] {
              twin.reset(q.head(m.nq() - 1), u);
            }).find("q.size() is " + std::to_string(m.nq() - 1)),
            std::string::npos);
  Eigen::VectorXd bad = q;
  bad[0] = NAN;
  EXPECT_NE(preconditionMessage([&] { twin.reset(bad, u); }).find("non-finite"), std::string::npos);
  interface::Command short_command(m);
  short_command.value.resize(m.nJoints() - 1);
  EXPECT_NE(preconditionMessage([&] { twin.write(short_command); }).find("command.value.size()"),
            std::string::npos);
  EXPECT_NE(
      preconditionMessage([] {
        twin::bekkerStaticSinkage(twin::WheelGeometry{0.0, 0.6}, terrain::SoilParameters{}, 1e4);
      }).find("wheel"),
      std::string::npos);
}

TEST(Preconditions, ThePlannerRefusesAWrongSizedOrNonFiniteStartAndGoal) {
  const model::Model& m = heap();
  terrain::TerrainSpec spec;
  spec.resolution = 0.5;
  const terrain::Terrain t = terrain::generate(spec, 1);
  const plan::Planner planner(m, t.map, plan::loadPlannerConfig(plan::defaultPlannerPath()));
  const Eigen::VectorXd q = m.nominalConfiguration();
  const std::string size = preconditionMessage([&] {
    planner.drive(q.head(m.nq() - 1), plan::DriveGoal{1.0, 0.0, 0.0});
  });
  EXPECT_NE(size.find("q_start.size() is " + std::to_string(m.nq() - 1)), std::string::npos)
      << size;
  EXPECT_NE(preconditionMessage([&] {
              planner.drive(q, plan::DriveGoal{NAN, 0.0, 0.0});
            }).find("finite goal"),
            std::string::npos);
  EXPECT_NE(preconditionMessage([&] {
              planner.drive(q, plan::DriveGoal{1.0, 0.0, 0.0}, 0.0);
            }).find("control_dt > 0"),
            std::string::npos);
  plan::StepGoal s;
  s.cycles = 0;
  EXPECT_NE(preconditionMessage([&] { planner.step(q, s); }).find("cycles ≥ 1"), std::string::npos);
}

}  // namespace
}  // namespace walkex
