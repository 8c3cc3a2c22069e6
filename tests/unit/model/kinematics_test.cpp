// Frame and CoM Jacobians and bias accelerations against central finite differences of forward
// kinematics on the configuration manifold (base rotation perturbed in B, as ω_B is).
#include <gtest/gtest.h>

#include "model_fixtures.hpp"
#include "walkex/model/center_of_mass.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::model {
namespace {

using test::along;
using test::heap;
using test::relativeError;

constexpr int kConfigurations = 60;
constexpr double kEps = 1e-6;

const std::vector<std::string> kFrames = {"LF_WHEEL_CENTER", "RF_WHEEL_CENTER", "LH_WHEEL_CENTER",
                                          "RH_WHEEL_CENTER", "SHOVEL"};

/// Central difference of a frame's placement: world-aligned [ṗ; ω] or local.
Matrix6Xd finiteDifferenceJacobian(const Model& model, const Eigen::VectorXd& q, int frame,
                                   ReferenceFrame ref) {
  Data dp(model), dm(model), d0(model);
  forwardKinematics(model, d0, q);
  Matrix6Xd J(6, model.nu());
  for (int k = 0; k < model.nu(); ++k) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(model.nu(), k);
    forwardKinematics(model, dp, along(model, q, e, kEps));
    forwardKinematics(model, dm, along(model, q, e, -kEps));
    Eigen::Vector3d v = (dp.p_frame[frame] - dm.p_frame[frame]) / (2 * kEps);
    Eigen::Vector3d w;
    if (ref == ReferenceFrame::kWorldAligned) {
      w = rotationLog(dp.R_frame[frame] * dm.R_frame[frame].transpose()) / (2 * kEps);
    } else {
      v = d0.R_frame[frame].transpose() * v;
      w = rotationLog(dm.R_frame[frame].transpose() * dp.R_frame[frame]) / (2 * kEps);
    }
    J.col(k) << v, w;
  }
  return J;
}

class FrameJacobian : public ::testing::TestWithParam<ReferenceFrame> {};

TEST_P(FrameJacobian, MatchesFiniteDifferencesOfKinematics) {
  const Model& model = heap();
  Data data(model);
  std::mt19937 rng(7);
  Matrix6Xd J(6, model.nu());
  double worst = 0.0;
  for (int c = 0; c < kConfigurations; ++c) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    forwardKinematics(model, data, q);
    for (const auto& name : kFrames) {
      const int f = model.frameId(name);
      frameJacobian(model, data, f, GetParam(), J);
      const double err = relativeError(J, finiteDifferenceJacobian(model, q, f, GetParam()));
      worst = std::max(worst, err);
      ASSERT_LE(err, 1e-6) << name << " at configuration " << c;
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

std::string axesName(const ::testing::TestParamInfo<ReferenceFrame>& info) {
  return info.param == ReferenceFrame::kWorldAligned ? "WorldAligned" : "Local";
}

INSTANTIATE_TEST_SUITE_P(Axes, FrameJacobian,
                         ::testing::Values(ReferenceFrame::kWorldAligned, ReferenceFrame::kLocal),
                         axesName);

TEST(FrameVelocity, EqualsJacobianTimesVelocity) {
  const Model& model = heap();
  Data data(model);
  std::mt19937 rng(11);
  Matrix6Xd J(6, model.nu());
  for (int c = 0; c < 20; ++c) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd u = test::randomVelocity(model, rng);
    forwardKinematics(model, data, q, u);
    for (const auto& name : kFrames) {
      for (auto ref : {ReferenceFrame::kWorldAligned, ReferenceFrame::kLocal}) {
        const int f = model.frameId(name);
        frameJacobian(model, data, f, ref, J);
        EXPECT_LE(relativeError(frameVelocity(model, data, f, ref), J * u), 1e-12) << name;
      }
    }
  }
}

class BiasAcceleration : public ::testing::TestWithParam<ReferenceFrame> {};

TEST_P(BiasAcceleration, MatchesFiniteDifferenceOfJacobianTimesVelocity) {
  const Model& model = heap();
  Data data(model), dp(model), dm(model);
  std::mt19937 rng(13);
  Matrix6Xd Jp(6, model.nu()), Jm(6, model.nu());
  for (int c = 0; c < kConfigurations; ++c) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd u = test::randomVelocity(model, rng);
    forwardKinematics(model, data, q, u);
    forwardKinematics(model, dp, along(model, q, u, kEps));
    forwardKinematics(model, dm, along(model, q, u, -kEps));
    for (const auto& name : kFrames) {
      const int f = model.frameId(name);
      frameJacobian(model, dp, f, GetParam(), Jp);
      frameJacobian(model, dm, f, GetParam(), Jm);
      const Vector6d fd = (Jp * u - Jm * u) / (2 * kEps);
      const Vector6d analytic = frameBiasAcceleration(model, data, f, GetParam());
      ASSERT_LE(relativeError(analytic, fd), 1e-6) << name << " at configuration " << c;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Axes, BiasAcceleration,
                         ::testing::Values(ReferenceFrame::kWorldAligned, ReferenceFrame::kLocal),
                         axesName);

TEST(CenterOfMassJacobian, MatchesFiniteDifferences) {
  const Model& model = heap();
  Data data(model), dp(model), dm(model);
  std::mt19937 rng(17);
  for (int c = 0; c < kConfigurations; ++c) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    forwardKinematics(model, data, q);
    centerOfMassJacobian(model, data);
    Matrix3Xd fd(3, model.nu());
    for (int k = 0; k < model.nu(); ++k) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(model.nu(), k);
      forwardKinematics(model, dp, along(model, q, e, kEps));
      forwardKinematics(model, dm, along(model, q, e, -kEps));
      centerOfMass(model, dp);
      centerOfMass(model, dm);
      fd.col(k) = (dp.com - dm.com) / (2 * kEps);
    }
    ASSERT_LE(relativeError(data.J_com, fd), 1e-6) << "configuration " << c;
  }
}

TEST(Mimic, FrontSteeringAxisStaysParallelToBaseZ) {
  const Model& model = heap();
  Data data(model);
  std::mt19937 rng(19);
  for (const char* leg : {"LF", "RF"}) {
    const int hfe = model.jointId(std::string(leg) + "_HFE");
    const int steer_body = model.joint(model.jointId(std::string(leg) + "_STEER")).body;
    const int steer_parent = model.body(steer_body).parent;
    const JointLimits& lim = model.joint(hfe).limits;
    for (int s = 0; s <= 20; ++s) {
      Eigen::VectorXd q = randomConfiguration(model, rng);
      q[model.joint(hfe).q_index] = lim.lower + (lim.upper - lim.lower) * s / 20.0;
      forwardKinematics(model, data, q);
      // The steering joint turns about z of its joint frame; that frame is the parent's
      // placement composed with the URDF origin, whose z must be the base's z.
      const Eigen::Vector3d axis = data.R_world[steer_parent] *
                                   model.body(steer_body).R_parent_joint *
                                   model.body(steer_body).axis;
      EXPECT_LE((axis - data.R_world[0].col(2)).norm(), 1e-12) << leg << " step " << s;
    }
  }
}

TEST(Mimic, ParallelJointsAreNotCoordinates) {
  const Model& model = heap();
  EXPECT_EQ(model.nJoints(), 23);
  EXPECT_EQ(model.nu(), 29);
  EXPECT_EQ(model.nq(), 30);
  EXPECT_FALSE(model.hasJoint("LF_PARALLEL"));
  const int body = model.bodyId("LF_PARALLEL_LINK");
  EXPECT_EQ(model.body(body).u_index, model.joint(model.jointId("LF_HFE")).u_index);
  EXPECT_DOUBLE_EQ(model.body(body).scale, -1.0);
}

TEST(Kinematics, NominalPostureMatchesTheMachineNotes) {
  // MACHINE.md: at the nominal posture every wheel centre is ≈ 0.31 m below BASE.
  const Model& model = heap();
  Data data(model);
  forwardKinematics(model, data, model.nominalConfiguration());
  for (const char* w : {"LF", "RF", "LH", "RH"}) {
    const double z = data.p_frame[model.frameId(std::string(w) + "_WHEEL_CENTER")].z();
    EXPECT_NEAR(z, -0.31, 0.015) << w;
  }
  // And at q = 0, the figures quoted there: LF (2.535, 1.620, 0.044), LH (−2.320, 1.255, 0.166).
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.nq());
  q0[6] = 1.0;
  forwardKinematics(model, data, q0);
  EXPECT_LE((data.p_frame[model.frameId("LF_WHEEL_CENTER")] - Eigen::Vector3d(2.535, 1.620, 0.044))
                .norm(),
            2e-3);
  EXPECT_LE((data.p_frame[model.frameId("LH_WHEEL_CENTER")] - Eigen::Vector3d(-2.320, 1.255, 0.166))
                .norm(),
            2e-3);
}

}  // namespace
}  // namespace walkex::model
