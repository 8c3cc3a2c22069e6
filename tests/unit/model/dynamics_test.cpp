// Mass matrix and inverse dynamics: internal consistency on HEAP (symmetry, definiteness,
// CRBA against RNEA, the energy identity behind Ṁ − 2C skew-symmetry) and closed forms for a
// single floating body and a double pendulum.
#include <cmath>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "model_fixtures.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/rnea.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::model {
namespace {

using test::along;
using test::heap;
using test::relativeError;

Eigen::MatrixXd massMatrixAt(const Model& model, Data& data, const Eigen::VectorXd& q) {
  forwardKinematics(model, data, q);
  massMatrix(model, data);
  return data.M;
}

Eigen::VectorXd nleAt(const Model& model, Data& data, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& u) {
  forwardKinematics(model, data, q, u);
  nonlinearEffects(model, data);
  return data.h;
}

TEST(MassMatrix, IsSymmetricPositiveDefinite) {
  const Model& model = heap();
  Data data(model);
  std::mt19937 rng(23);
  for (int c = 0; c < 50; ++c) {
    const Eigen::MatrixXd M = massMatrixAt(model, data, randomConfiguration(model, rng));
    EXPECT_LE((M - M.transpose()).norm(), 1e-12 * M.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << "configuration " << c;
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M).info(), Eigen::Success);
  }
}

TEST(MassMatrix, ColumnsEqualInverseDynamicsOfUnitAccelerations) {
  const Model& model = heap();
  Data data(model);
  std::mt19937 rng(29);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nu());
  for (int c = 0; c < 10; ++c) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::MatrixXd M = massMatrixAt(model, data, q);
    rnea(model, data, q, zero, zero);
    const Eigen::VectorXd g = data.tau;
    for (int j = 0; j < model.nu(); ++j) {
      rnea(model, data, q, zero, Eigen::VectorXd::Unit(model.nu(), j));
      ASSERT_LE(relativeError(data.tau - g, M.col(j)), 1e-10) << "column " << j;
    }
  }
}

TEST(InverseDynamics, EqualsMassMatrixTimesAccelerationPlusNonlinearEffects) {
  const Model& model = heap();
  Data data(model);
  std::mt19937 rng(31);
  for (int c = 0; c < 50; ++c) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd u = test::randomVelocity(model, rng);
    const Eigen::VectorXd ud = test::randomVelocity(model, rng, 2.0);
    const Eigen::MatrixXd M = massMatrixAt(model, data, q);
    const Eigen::VectorXd h = nleAt(model, data, q, u);
    rnea(model, data, q, u, ud);
    ASSERT_LE(relativeError(data.tau, M * ud + h), 1e-10) << "configuration " << c;
  }
}

TEST(NonlinearEffects, VelocityTermsAreQuadraticInVelocity) {
  const Model& model = heap();
  Data data(model);
  std::mt19937 rng(37);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  const Eigen::VectorXd u = test::randomVelocity(model, rng);
  const Eigen::VectorXd g = nleAt(model, data, q, Eigen::VectorXd::Zero(model.nu()));
  const Eigen::VectorXd c1 = nleAt(model, data, q, u) - g;
  const Eigen::VectorXd c3 = nleAt(model, data, q, 3.0 * u) - g;
  EXPECT_LE(relativeError(c3, 9.0 * c1), 1e-10);
  EXPECT_GT(c1.norm(), 1.0);  // the test would be vacuous without velocity terms
}

// Ṁ − 2C skew-symmetric means uᵀ(Ṁ − 2C)u = 0: the power of the velocity-product forces equals
// the rate of change of kinetic energy at constant u, uᵀṀu = 2uᵀ(h(q,u) − g(q)). Ṁ by central
// differences along q(t) = q ⊞ u·t; this holds for the quasi-velocities ω_B too (energy balance).
TEST(MassMatrix, DerivativeMinusTwiceCoriolisIsSkewAlongTheMotion) {
  const Model& model = heap();
  Data data(model);
  std::mt19937 rng(41);
  constexpr double eps = 1e-6;
  for (int c = 0; c < 30; ++c) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd u = test::randomVelocity(model, rng);
    const Eigen::MatrixXd Mdot = (massMatrixAt(model, data, along(model, q, u, eps)) -
                                  massMatrixAt(model, data, along(model, q, u, -eps))) /
                                 (2 * eps);
    const Eigen::VectorXd Cu =
        nleAt(model, data, q, u) - nleAt(model, data, q, Eigen::VectorXd::Zero(model.nu()));
    const double lhs = u.dot(Mdot * u);
    const double rhs = 2.0 * u.dot(Cu);
    ASSERT_NEAR(lhs, rhs, 1e-6 * std::max(1.0, std::abs(rhs))) << "configuration " << c;
  }
}

// ---- closed forms ---------------------------------------------------------------------------

const char* kSingleBody = R"(<?xml version="1.0"?>
<robot name="single">
  <link name="B">
    <inertial>
      <origin xyz="0.3 -0.2 0.1" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.4" ixy="0.05" ixz="0" iyy="0.7" iyz="-0.02" izz="0.9"/>
    </inertial>
  </link>
</robot>)";

TEST(ClosedForm, SingleFloatingBodyMassMatrixAndGravity) {
  const Model model = buildModel(kSingleBody, "single.urdf", nullptr);
  Data data(model);
  const double m = 5.0;
  const Eigen::Vector3d c(0.3, -0.2, 0.1);
  Eigen::Matrix3d Ic;
  Ic << 0.4, 0.05, 0, 0.05, 0.7, -0.02, 0, -0.02, 0.9;
  std::mt19937 rng(43);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  const Eigen::Matrix3d R = model::baseQuaternion(q).toRotationMatrix();
  // T = ½m|v + R(ω×c)|² + ½ωᵀIcω with v in I and ω in B.
  Eigen::MatrixXd M(6, 6);
  M.block<3, 3>(0, 0) = m * Eigen::Matrix3d::Identity();
  M.block<3, 3>(0, 3) = -m * R * skew(c);
  M.block<3, 3>(3, 0) = M.block<3, 3>(0, 3).transpose();
  M.block<3, 3>(3, 3) = Ic + m * skew(c).transpose() * skew(c);
  EXPECT_LE(relativeError(massMatrixAt(model, data, q), M), 1e-12);
  // Holding it still takes −m g and the moment of gravity about the origin, in B.
  const Eigen::Vector3d g(0, 0, -9.81);
  Eigen::VectorXd h(6);
  h << -m * g, R.transpose() * ((R * c).cross(-m * g));
  EXPECT_LE(relativeError(nleAt(model, data, q, Eigen::VectorXd::Zero(6)), h), 1e-12);
}

TEST(ClosedForm, SingleFloatingBodyEulerEquations) {
  // With the centre of mass at the origin the angular rows are Euler's: Iω̇ + ω × Iω.
  const std::string xml =
      std::string(kSingleBody).replace(std::string(kSingleBody).find("0.3 -0.2 0.1"), 12, "0 0 0");
  const Model model = buildModel(xml, "single.urdf", nullptr);
  Data data(model);
  Eigen::Matrix3d Ic;
  Ic << 0.4, 0.05, 0, 0.05, 0.7, -0.02, 0, -0.02, 0.9;
  std::mt19937 rng(47);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  Eigen::VectorXd u(6), ud(6);
  u << 0.3, -1.0, 2.0, 0.7, -0.4, 1.1;
  ud << 0.2, 0.1, -0.3, 1.5, 0.5, -2.0;
  rnea(model, data, q, u, ud);
  const Eigen::Vector3d w = u.tail<3>();
  Eigen::VectorXd tau(6);
  tau << 5.0 * (ud.head<3>() - Eigen::Vector3d(0, 0, -9.81)), Ic * ud.tail<3>() + w.cross(Ic * w);
  EXPECT_LE(relativeError(data.tau, tau), 1e-12);
}

// Two links swinging about y, each a box 1 m long along x with its centre at lc = 0.5 m.
const char* kDoublePendulum = R"(<?xml version="1.0"?>
<robot name="pendulum">
  <link name="base">
    <inertial><origin xyz="0 0 0"/><mass value="50"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" velocity="10" effort="100"/></joint>
  <link name="l1">
    <inertial><origin xyz="0.5 0 0"/><mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.17" iyz="0" izz="0.17"/></inertial>
  </link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" velocity="10" effort="100"/></joint>
  <link name="l2">
    <inertial><origin xyz="0.5 0 0"/><mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.13" iyz="0" izz="0.13"/></inertial>
  </link>
</robot>)";

TEST(ClosedForm, DoublePendulumMassMatrixCoriolisAndGravity) {
  const Model model = buildModel(kDoublePendulum, "pendulum.urdf", nullptr);
  ASSERT_EQ(model.nJoints(), 2);
  Data data(model);
  const double m1 = 2.0, m2 = 1.5, l1 = 1.0, lc1 = 0.5, lc2 = 0.5, I1 = 0.17, I2 = 0.13, g = 9.81;
  const int k1 = model.joint(model.jointId("j1")).u_index;
  const int k2 = model.joint(model.jointId("j2")).u_index;
  std::mt19937 rng(53);
  for (int c = 0; c < 10; ++c) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
    q[6] = 1.0;  // base fixed at the origin, level: joint blocks are the fixed-base dynamics
    const double q1 = std::uniform_real_distribution<double>(-3, 3)(rng);
    const double q2 = std::uniform_real_distribution<double>(-3, 3)(rng);
    q[model.joint(0).q_index] = q1;
    q[model.joint(1).q_index] = q2;
    const double d1 = std::normal_distribution<double>(0, 1)(rng);
    const double d2 = std::normal_distribution<double>(0, 1)(rng);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(model.nu());
    u[k1] = d1;
    u[k2] = d2;
    const Eigen::MatrixXd M = massMatrixAt(model, data, q);
    const double c2 = std::cos(q2), s2 = std::sin(q2);
    EXPECT_NEAR(M(k1, k1),
                I1 + I2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2), 1e-12);
    EXPECT_NEAR(M(k1, k2), I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2), 1e-12);
    EXPECT_NEAR(M(k2, k2), I2 + m2 * lc2 * lc2, 1e-12);
    // Rotation about +y takes +x towards −z: heights z1 = −lc1 sin q1, z2 = −l1 sin q1 − lc2
    // sin(q1+q2).
    const Eigen::VectorXd h = nleAt(model, data, q, u);
    const double grav1 =
        -g * (m1 * lc1 * std::cos(q1) + m2 * (l1 * std::cos(q1) + lc2 * std::cos(q1 + q2)));
    const double grav2 = -g * m2 * lc2 * std::cos(q1 + q2);
    const double cor1 = -m2 * l1 * lc2 * s2 * (2 * d1 * d2 + d2 * d2);
    const double cor2 = m2 * l1 * lc2 * s2 * d1 * d1;
    EXPECT_NEAR(h[k1], grav1 + cor1, 1e-11);
    EXPECT_NEAR(h[k2], grav2 + cor2, 1e-11);
  }
}

}  // namespace
}  // namespace walkex::model
