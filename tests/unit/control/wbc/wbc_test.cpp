// The whole-body controller's pieces against independent oracles: contact-point kinematics
// against finite differences, the static solution against m·g and the friction pyramid, the
// rolling constraint in a turn, the mixer's mode discipline, the wheel loop without encoders.
#include <cmath>
#include <limits>
#include <tuple>

#include <gtest/gtest.h>

#include "walkex/control/controller.hpp"
#include "walkex/control/ik/ik_controller.hpp"
#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/control/wbc/whole_body_controller.hpp"
#include "walkex/model/configuration.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"

namespace walkex::control {
namespace {

const model::Model& heap() {
  static const model::Model m =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return m;
}
const ControllerConfig& config() {
  static const ControllerConfig c = loadControllerConfig(defaultControllerPath());
  return c;
}
std::array<Eigen::Vector3d, interface::kLegs> up() {
  std::array<Eigen::Vector3d, interface::kLegs> n;
  n.fill(Eigen::Vector3d::UnitZ());
  return n;
}

/// A random but plausible state: nominal posture perturbed, base tilted a little, moving.
void randomState(std::mt19937& rng, Eigen::VectorXd& q, Eigen::VectorXd& u) {
  const model::Model& m = heap();
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  q = m.nominalConfiguration();
  for (int i = 7; i < m.nq(); ++i) q[i] += 0.1 * d(rng);
  const Eigen::Quaterniond tilt = Eigen::AngleAxisd(0.05 * d(rng), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(0.05 * d(rng), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(d(rng), Eigen::Vector3d::UnitZ());
  q.segment<4>(3) = tilt.coeffs();
  u = Eigen::VectorXd::Zero(m.nu());
  for (int i = 0; i < m.nu(); ++i) u[i] = 0.3 * d(rng);
}

TEST(ContactKinematics, JacobianAndBiasMatchFiniteDifferences) {
  const model::Model& m = heap();
  std::mt19937 rng(3);
  Eigen::VectorXd q, u, qp, qm;
  model::Data data(m);
  ContactKinematics ck(m, 0.6296);
  const double h = 1e-6;
  for (int trial = 0; trial < 5; ++trial) {
    randomState(rng, q, u);
    model::forwardKinematics(m, data, q, u);
    ck.update(data, up());
    qp.resize(m.nq());
    qm.resize(m.nq());
    model::integrate(m, q, u, h, qp);
    model::integrate(m, q, u, -h, qm);
    model::Data dp(m), dm(m);
    model::forwardKinematics(m, dp, qp, u);
    model::forwardKinematics(m, dm, qm, u);
    for (int l = 0; l < interface::kLegs; ++l) {
      const WheelContactKinematics& w = ck.wheel(l);
      // J u against the point's velocity.
      EXPECT_LT((w.J * u - w.velocity).norm(), 1e-9);
      // J̇u against the finite difference, along the motion with u̇ = 0, of the velocity of the
      // material point of W at the contact (its offset d carried rigidly with W).
      const int f = ck.frame(l);
      const Eigen::Vector3d d0 = w.point - data.p_frame[f];
      const auto pointVelocity = [&](const model::Data& d) {
        const model::Vector6d tw =
            model::frameVelocity(m, d, f, model::ReferenceFrame::kWorldAligned);
        const Eigen::Vector3d dd = d.R_frame[f] * data.R_frame[f].transpose() * d0;
        return Eigen::Vector3d(tw.head<3>() + tw.tail<3>().cross(dd));
      };
      const Eigen::Vector3d fd = (pointVelocity(dp) - pointVelocity(dm)) / (2 * h);
      EXPECT_LT((fd - w.bias).norm(), 1e-5 * (1.0 + w.bias.norm())) << "leg " << l;
    }
  }
}

TEST(WholeBodyController, StaticStandingCarriesTheWeightInsideThePyramid) {
  const model::Model& m = heap();
  Eigen::VectorXd q = m.nominalConfiguration();
  q[2] = 0.9;
  const interface::Reference ref = standReference(m, q, 0.1, 0.01);
  interface::ReferencePoint p(m);
  ref.sample(0.0, p);
  WholeBodyController wbc(m, config());
  ASSERT_TRUE(wbc.update(p.q, Eigen::VectorXd::Zero(m.nu()), p, up()));
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  const double mu = config().contact.friction_coefficient / std::sqrt(2.0);
  for (int l = 0; l < interface::kLegs; ++l) {
    const Eigen::Vector3d f = wbc.contactForce(l);
    total += f;
    EXPECT_GE(f.z(), config().contact.min_normal_force - 1e-6);
    const WheelContactKinematics& w = wbc.contacts().wheel(l);
    EXPECT_LE(std::abs(f.dot(w.e_x)), mu * f.z() + 1e-6);
    EXPECT_LE(std::abs(f.dot(w.e_y)), mu * f.z() + 1e-6);
  }
  EXPECT_NEAR(total.z(), m.totalMass() * 9.81, 1e-6 * m.totalMass() * 9.81);
  EXPECT_NEAR(total.head<2>().norm(), 0.0, 1e-6 * m.totalMass());
  // At rest on the reference the tasks ask for nothing; what remains is the last level trading
  // ‖u̇‖ against ‖λ/W‖ (equal weights): accelerations of order 1e-5 for a lighter force set.
  EXPECT_LT(wbc.acceleration().norm(), 1e-4);
  // Torques are the joint rows of the EoM at that solution: M u̇ + h − Jᵀλ with u̇ = 0.
  Eigen::VectorXd tau = wbc.data().h.tail(m.nJoints());
  for (int l = 0; l < interface::kLegs; ++l)
    tau -= wbc.contacts().wheel(l).J.rightCols(m.nJoints()).transpose() * wbc.contactForce(l);
  EXPECT_LT((tau - wbc.jointTorques()).norm(), 1e-6 * tau.norm());
}

TEST(WholeBodyController, OnASlopeThePyramidsStandOnTheGroundsNormal) {
  // The same stand with the ground's normal 10° about x: every force inside the pyramid about it.
  const model::Model& m = heap();
  Eigen::VectorXd q = m.nominalConfiguration();
  q[2] = 0.9;
  const interface::Reference ref = standReference(m, q, 0.1, 0.01);
  interface::ReferencePoint p(m);
  ref.sample(0.0, p);
  WholeBodyController wbc(m, config());
  const Eigen::Vector3d n =
      Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  wbc.setFrictionConeNormal(n);
  EXPECT_LT((wbc.frictionConeNormal() - n).norm(), 1e-12);
  ASSERT_TRUE(wbc.update(p.q, Eigen::VectorXd::Zero(m.nu()), p, up()));
  const double mu = config().contact.friction_coefficient / std::sqrt(2.0);
  // The rows themselves: per wheel four edges (±t − μ/√2 n)ᵀλ ≤ 0 with t ⟂ n, and −nᵀλ ≤ −f_min.
  // (A vertical load is inside both a +z and this pyramid: the forces alone cannot tell them.)
  const WholeBodyController::Bounds& cone = wbc.frictionBounds();
  ASSERT_EQ(cone.rows, 5 * interface::kLegs);
  for (int l = 0; l < interface::kLegs; ++l)
    for (int k = 0; k < 5; ++k) {
      const Eigen::Vector3d row = cone.D.block<1, 3>(5 * l + k, m.nu() + 3 * l).transpose();
      const Eigen::Vector3d t = row - row.dot(n) * n;
      EXPECT_NEAR(row.dot(n), k < 4 ? -mu : -1.0, 1e-12) << l << " " << k;
      EXPECT_NEAR(t.norm(), k < 4 ? 1.0 : 0.0, 1e-12) << l << " " << k;
    }
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int l = 0; l < interface::kLegs; ++l) {
    const Eigen::Vector3d f = wbc.contactForce(l);
    total += f;
    EXPECT_GE(f.dot(n), config().contact.min_normal_force - 1e-6);
    const Eigen::Vector3d& ex = wbc.contacts().wheel(l).e_x;
    const Eigen::Vector3d tx = (ex - ex.dot(n) * n).normalized(), ty = n.cross(tx);
    EXPECT_LE(std::abs(f.dot(tx)), mu * f.dot(n) + 1e-6) << l;
    EXPECT_LE(std::abs(f.dot(ty)), mu * f.dot(n) + 1e-6) << l;
  }
  EXPECT_NEAR(total.z(), m.totalMass() * 9.81, 1e-6 * m.totalMass() * 9.81);
}

TEST(WholeBodyController, BaseTaskRowsAreTheBaseFrameJacobianAndPdLaw) {
  const model::Model& m = heap();
  std::mt19937 rng(5);
  Eigen::VectorXd q, u;
  randomState(rng, q, u);
  interface::ReferencePoint p(m);
  p.q = q;
  p.q[2] += 0.05;  // 5 cm below the reference
  p.u = u;
  WholeBodyController wbc(m, config());
  wbc.update(q, u, p, up());
  const auto& task = wbc.baseRollPitchHeightTask();
  // Height row: d/dt² z = J_z u̇ + bias; FD of the base height along u̇ = e_k.
  model::Data d0(m);
  model::forwardKinematics(m, d0, q, u);
  model::Matrix6Xd J(6, m.nu());
  model::frameJacobian(m, d0, m.frameId("BASE"), model::ReferenceFrame::kWorldAligned, J);
  EXPECT_LT((task.A.row(2).head(m.nu()) - J.row(2)).norm(), 1e-12);
  EXPECT_LT((task.A.block(0, 0, 2, m.nu()) - J.block(3, 0, 2, m.nu())).norm(), 1e-12);
  // Right-hand side: kp·e + kd·ė − J̇u with e = +5 cm, ė = 0 (same velocities).
  const double bias_z = model::frameBiasAcceleration(m, d0, m.frameId("BASE"),
                                                     model::ReferenceFrame::kWorldAligned)[2];
  EXPECT_NEAR(task.b[2], config().base.height.kp() * 0.05 - bias_z, 1e-9);
}

TEST(WholeBodyController, AMinimumClearanceLiftsTheHeightTargetAboveTheStanceWheels) {
  // The plan's base 5 cm below the state. A clearance that puts the floor 10 cm above the base
  // (over the stance wheels' mean contact height) makes the height row aim at the floor, not at
  // the plan; a floor below the plan leaves the row as the plan makes it.
  const model::Model& m = heap();
  std::mt19937 rng(5);
  Eigen::VectorXd q, u;
  randomState(rng, q, u);
  u.setZero();
  model::Data d0(m);
  model::forwardKinematics(m, d0, q, u);
  const double bias_z = model::frameBiasAcceleration(m, d0, m.frameId("BASE"),
                                                     model::ReferenceFrame::kWorldAligned)[2];
  interface::ReferencePoint p(m);
  p.q = q;
  p.q[2] -= 0.05;
  p.u = u;
  const auto heightRhs = [&](double clearance, double& ground) {
    ControllerConfig c = config();
    c.base.height.integral = 0.0;
    c.base.min_clearance_m = clearance;
    WholeBodyController wbc(m, c);
    wbc.update(q, u, p, up());
    ground = 0.0;
    for (int l = 0; l < interface::kLegs; ++l)
      ground += wbc.contacts().wheel(l).point.z() / interface::kLegs;
    return wbc.baseRollPitchHeightTask().b[2];
  };
  double ground = 0.0;
  const double z = d0.p_frame[m.frameId("BASE")].z();
  const double free = heightRhs(0.0, ground);
  EXPECT_NEAR(free, config().base.height.kp() * -0.05 - bias_z, 1e-9);
  const double clearance = z - ground + 0.1;  // 10 cm above where the base is
  EXPECT_NEAR(heightRhs(clearance, ground), config().base.height.kp() * 0.1 - bias_z, 1e-9);
  EXPECT_NEAR(heightRhs(z - 0.2 - ground, ground), free, 1e-12);  // below the plan: no effect
}

TEST(WholeBodyController, EveryMotionTaskIsItsAccelerationByFiniteDifferences) {
  // With the reference equal to the measured state (no error, same velocities, no pursuit
  // target), a motion task reads A u̇ = b ⇔ A u̇ − b = (task acceleration) − (desired = 0), so
  // A u̇ − b must equal the task quantity's acceleration for any u̇: checked against a finite
  // difference of its velocity along (q, u, u̇), for base, wheel heading, wheel x/y and shovel.
  const model::Model& m = heap();
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd q, u;
  randomState(rng, q, u);
  Eigen::VectorXd udot(m.nu());
  for (int i = 0; i < m.nu(); ++i) udot[i] = d(rng);
  model::Data data(m);
  model::forwardKinematics(m, data, q, u);
  interface::ReferencePoint p(m);
  p.q = q;
  p.u = u;
  ContactKinematics ck(m, 0.6296);
  ck.update(data, up());
  for (int l = 0; l < interface::kLegs; ++l) {
    p.wheel_position[l] = ck.wheel(l).point;
    p.wheel_velocity[l] = ck.wheel(l).velocity;
  }
  const int shovel = m.frameId("SHOVEL");
  p.shovel_position = data.p_frame[shovel];
  p.shovel_orientation = Eigen::Quaterniond(data.R_frame[shovel]);
  p.shovel_twist = model::frameVelocity(m, data, shovel, model::ReferenceFrame::kWorldAligned);
  WholeBodyController wbc(m, config());
  wbc.update(q, u, p, up());
  // The state a step h later (and before), with u̇ applied.
  const double h = 1e-6;
  const auto stepped = [&](double s, model::Data& out) {
    Eigen::VectorXd qs(m.nq());
    const Eigen::VectorXd us = u + s * udot;
    model::integrate(m, q, u + 0.5 * s * udot, s, qs);
    model::forwardKinematics(m, out, qs, us);
  };
  model::Data dp(m), dm(m);
  stepped(h, dp);
  stepped(-h, dm);
  const auto fdTwist = [&](int frame) {
    return model::Vector6d(
        (model::frameVelocity(m, dp, frame, model::ReferenceFrame::kWorldAligned) -
         model::frameVelocity(m, dm, frame, model::ReferenceFrame::kWorldAligned)) /
        (2 * h));
  };
  const auto lhs = [&](const WholeBodyController::Task& t) {
    return Eigen::VectorXd(t.A.topRows(t.rows).leftCols(m.nu()) * udot - t.b.head(t.rows));
  };
  const model::Vector6d a_base = fdTwist(m.frameId("BASE"));
  const Eigen::VectorXd rph = lhs(wbc.baseRollPitchHeightTask()), yxy = lhs(wbc.baseYawXyTask());
  EXPECT_NEAR(rph[0], a_base[3], 1e-4);
  EXPECT_NEAR(rph[1], a_base[4], 1e-4);
  EXPECT_NEAR(rph[2], a_base[2], 1e-4);
  EXPECT_NEAR(yxy[0], a_base[5], 1e-4);
  EXPECT_NEAR(yxy[1], a_base[0], 1e-4);
  EXPECT_NEAR(yxy[2], a_base[1], 1e-4);
  const Eigen::VectorXd sh = lhs(wbc.shovelTask());
  EXPECT_LT((sh - fdTwist(shovel)).norm(), 1e-4 * (1.0 + sh.norm()));
  const Eigen::VectorXd wy = lhs(wbc.wheelYawTask()), wxy = lhs(wbc.wheelXyTask());
  for (int l = 0; l < interface::kLegs; ++l) {
    const auto& w = wbc.contacts().wheel(l);
    EXPECT_NEAR(wy[l], w.normal.dot(fdTwist(ck.frame(l)).tail<3>()), 1e-4) << l;
    // The W-fixed contact point's acceleration: frame acceleration + α × d + ω × (ω × d).
    const model::Vector6d a = fdTwist(ck.frame(l));
    const Eigen::Vector3d dd = w.point - data.p_frame[ck.frame(l)];
    const Eigen::Vector3d a_point =
        a.head<3>() + a.tail<3>().cross(dd) + w.omega.cross(w.omega.cross(dd));
    EXPECT_NEAR(wxy[2 * l], w.e_x.dot(a_point), 1e-4) << l;
    EXPECT_NEAR(wxy[2 * l + 1], w.e_y.dot(a_point), 1e-4) << l;
  }
}

TEST(WholeBodyController, RollingConstraintHoldsInAConstantSpeedTurn) {
  // The machine turning about a vertical axis through P, each wheel steered so that its axle
  // points at P: no contact point slides sideways. One step with the WBC's u̇ keeps that (to
  // O(dt²)) because the rolling rows keep the ė_y·v term; without it, e_y·a = 0 would let the
  // lateral velocity grow by the centripetal v²/R·dt.
  const model::Model& m = heap();
  Eigen::VectorXd q = m.nominalConfiguration();
  q[2] = 0.9;
  model::Data data(m);
  const Eigen::Vector3d P(0.0, 12.0, 0.0);  // 12 m to the left
  for (int iter = 0; iter < 30;
       ++iter) {  // steer each wheel's axle through P (the hubs sit off the steering axes)
    model::forwardKinematics(m, data, q, Eigen::VectorXd::Zero(m.nu()));
    ContactKinematics ck(m, 0.6296);
    ck.update(data, up());
    for (int l = 0; l < interface::kLegs; ++l) {
      const std::string leg = interface::kLegNames[l];
      const Eigen::Vector3d r = P - ck.wheel(l).point;
      const double want = std::atan2(r.y(), r.x()) - M_PI / 2;  // e_x ⟂ r
      const double have = ck.wheel(l).yaw;
      q[m.joint(m.jointId(leg + "_STEER")).q_index] += std::remainder(want - have, 2 * M_PI);
    }
  }
  const double yaw_rate = 0.1;  // rad/s: 1.2 m/s at the base
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  const Eigen::Vector3d w(0, 0, yaw_rate);
  u.head<3>() = w.cross(q.head<3>() - P);       // the base origin on its circle
  u.segment<3>(3) = w;                          // base level: body ω = world ω
  for (int l = 0; l < interface::kLegs; ++l) {  // wheels roll with the ground speed
    const std::string leg = interface::kLegNames[l];
    model::forwardKinematics(m, data, q, u);
    const int f = m.frameId(leg + "_WHEEL_CENTER");
    u[m.joint(m.jointId(leg + "_WHEEL")).u_index] = (w.cross(data.p_frame[f] - P)).norm() / 0.6296;
  }
  interface::ReferencePoint p(m);
  p.q = q;
  p.u = u;
  WholeBodyController wbc(m, config());
  ASSERT_TRUE(wbc.update(q, u, p, up()));
  double before = 0.0;
  for (int l = 0; l < interface::kLegs; ++l) {
    const auto& k = wbc.contacts().wheel(l);
    before = std::max(before, std::abs(k.e_y.dot(k.velocity)));
  }
  EXPECT_LT(before, 1e-3);  // the set-up: no sideways slip now
  // Semi-implicit Euler step with the WBC's accelerations, then the lateral velocities again.
  const double dt = 1e-3;
  const Eigen::VectorXd u1 = u + dt * wbc.acceleration();
  Eigen::VectorXd q1(m.nq());
  model::integrate(m, q, u1, dt, q1);
  model::forwardKinematics(m, data, q1, u1);
  ContactKinematics after(m, 0.6296);
  after.update(data, up());
  for (int l = 0; l < interface::kLegs; ++l) {
    const auto& k = after.wheel(l);
    const double centripetal = std::pow(k.velocity.norm(), 2) / (k.point - P).head<2>().norm();
    EXPECT_LT(std::abs(k.e_y.dot(k.velocity)), before + 0.05 * centripetal * dt) << l;
    EXPECT_GT(centripetal * dt, 1e-4);  // the term the test would otherwise miss is not tiny
  }
}

TEST(IkController, KeepsTheRollingConstraintAndTracksTheShovelTwist) {
  // A moving machine and a shovel asked to move: the IK's joint velocities, with the base as
  // estimated, give the stance wheels no lateral or normal contact velocity and the shovel the
  // asked twist (it has the arm's 7 joints for 6 rows).
  const model::Model& m = heap();
  std::mt19937 rng(11);
  Eigen::VectorXd q, u;
  randomState(rng, q, u);
  model::Data data(m);
  model::forwardKinematics(m, data, q, u);
  ContactKinematics ck(m, 0.6296);
  ck.update(data, up());
  interface::ReferencePoint p(m);
  p.q = q;
  p.u = u;
  const int shovel = m.frameId("SHOVEL");
  p.shovel_position = data.p_frame[shovel];
  p.shovel_orientation = Eigen::Quaterniond(data.R_frame[shovel]);
  p.shovel_twist << 0.1, -0.05, 0.08, 0.02, -0.03, 0.05;
  IkController ik(m, config());
  ASSERT_TRUE(ik.update(data, ck, q, u, p));
  Eigen::VectorXd u_ik = u;
  u_ik.tail(m.nJoints()) = ik.jointVelocities();
  for (int l = 0; l < interface::kLegs; ++l) {
    const auto& w = ck.wheel(l);
    EXPECT_NEAR(w.e_y.dot(w.J * u_ik), 0.0, 1e-8) << l;
    EXPECT_NEAR(w.normal.dot(w.J * u_ik), 0.0, 1e-8) << l;
  }
  model::Matrix6Xd J(6, m.nu());
  model::frameJacobian(m, data, shovel, model::ReferenceFrame::kWorldAligned, J);
  EXPECT_LT((J * u_ik - p.shovel_twist).norm(), 1e-6);
  for (const model::Joint& j : m.joints())
    EXPECT_LE(std::abs(ik.jointVelocities()[j.index]), j.limits.velocity + 1e-9) << j.name;
}

TEST(IkController, ASwingingLegsSteerFollowsItsPlanOnlyWithALever) {
  // LF swings, its HAA 0.1 rad behind a plan whose hub is where the planned joints put it. The
  // hub alone (lever 0) has the leg's three joints for its three rows: it turns STEER, which the
  // plan holds, to make up for HAA (STEER is offset from the hub by 0.54 m). With the STEER row
  // at the hub's level STEER stays nearer its plan, and HAA still moves towards its own.
  const model::Model& m = heap();
  Eigen::VectorXd q = m.nominalConfiguration();
  q[2] = 0.9;
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  interface::ReferencePoint p(m);
  p.q = q;
  p.u = u;
  p.stance = {false, true, true, true};
  const model::Joint& haa = m.joint(m.jointId("LF_HAA"));
  const model::Joint& steer = m.joint(m.jointId("LF_STEER"));
  p.q[haa.q_index] += 0.1;
  model::Data planned(m);
  model::forwardKinematics(m, planned, p.q, p.u);
  ContactKinematics ck_plan(m, 0.6296);
  ck_plan.update(planned, up());
  const int shovel = m.frameId("SHOVEL");
  p.shovel_position = planned.p_frame[shovel];
  p.shovel_orientation = Eigen::Quaterniond(planned.R_frame[shovel]);
  for (int l = 0; l < interface::kLegs; ++l) p.wheel_position[l] = ck_plan.wheel(l).point;
  model::Data data(m);
  model::forwardKinematics(m, data, q, u);
  ContactKinematics ck(m, 0.6296);
  ck.update(data, up());
  const auto steerAndHaa = [&](double lever) {
    ControllerConfig c = config();
    c.ik.swing_steer_lever_m = lever;
    IkController ik(m, c);
    EXPECT_TRUE(ik.update(data, ck, q, u, p));
    return std::pair{ik.jointVelocities()[steer.index], ik.jointVelocities()[haa.index]};
  };
  const auto [steer_alone, haa_alone] = steerAndHaa(0.0);
  const auto [steer_row, haa_row] = steerAndHaa(0.5);
  RecordProperty("steer_alone", std::to_string(steer_alone));
  RecordProperty("steer_with_row", std::to_string(steer_row));
  EXPECT_GT(std::abs(steer_alone), 0.02);
  EXPECT_LT(std::abs(steer_row), 0.5 * std::abs(steer_alone));
  EXPECT_GT(haa_alone, 0.0);
  EXPECT_GT(haa_row, 0.0);
}

TEST(ScriptedReference, ArcsAreRollingConsistent) {
  // Driving an arc, every wheel's planned contact-point velocity lies along its planned rolling
  // direction (no planned sideways slip), and its planned spin matches its own ground speed.
  const model::Model& m = heap();
  Eigen::VectorXd q = m.nominalConfiguration();
  q[2] = 0.86;
  StraightDrive d;
  d.distance = 6.0;
  d.start_delay = 2.0;
  d.curvature = 1.0 / 12.0;
  const interface::Reference ref = straightDriveReference(m, q, d, 16.0, 0.01);
  model::Data data(m);
  ContactKinematics ck(m, 0.6296);
  interface::ReferencePoint p(m);
  int checked = 0;
  for (double t = 4.0; t < 12.0; t += 0.5) {  // cruising
    ref.sample(t, p);
    model::forwardKinematics(m, data, p.q, p.u);
    ck.update(data, up());
    for (int l = 0; l < interface::kLegs; ++l) {
      const auto& w = ck.wheel(l);
      const double speed = p.wheel_velocity[l].norm();
      ASSERT_GT(speed, 0.3);
      EXPECT_LT(std::abs(w.e_y.dot(p.wheel_velocity[l])), 0.02 * speed)
          << "t " << t << " leg " << l;
      const double spin =
          p.u[m.joint(m.jointId(std::string(interface::kLegNames[l]) + "_WHEEL")).u_index];
      EXPECT_NEAR(spin * 0.6296, w.e_x.dot(p.wheel_velocity[l]), 0.02 * speed)
          << "t " << t << " leg " << l;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 64);
}

TEST(Mixer, NeverSendsATorqueToAVelocityJoint) {
  const model::Model& m = heap();
  Mixer mixer(m);
  interface::Command a(m), b(m);
  Eigen::VectorXd velocities = Eigen::VectorXd::Constant(m.nJoints(), 0.1);
  std::array<double, interface::kLegs> wheels{1.0, 1.0, 1.0, 1.0};
  mixer.mix(Eigen::VectorXd::Constant(m.nJoints(), 1e3), velocities, wheels, a);
  mixer.mix(Eigen::VectorXd::Constant(m.nJoints(), -9e9), velocities, wheels, b);
  for (const model::Joint& j : m.joints()) {
    const int i = j.index;
    if (j.mode == model::ActuationMode::kVelocity) {
      EXPECT_EQ(a.value[i], b.value[i]) << j.name;  // torques never reach it
      EXPECT_LE(std::abs(a.value[i]), j.limits.velocity) << j.name;
    } else {
      EXPECT_EQ(b.value[i], -j.limits.effort) << j.name;  // clamped to the relief pressure
    }
  }
  EXPECT_EQ(a.value[m.jointId("LF_WHEEL")], 1.0);
  EXPECT_EQ(a.value[m.jointId("TURN")], 0.1);
}

TEST(WheelSpeedController, FeedsForwardTheRollingSpeedAndIntegratesWithAntiWindup) {
  WheelSpeedGains g;
  g.radius = heap().wheelRadius();
  g.kp = 2.0;
  g.ki = 1.0;
  g.integral_limit = 0.3;
  WheelSpeedController c(g);
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX();
  // On the reference: only the feed-forward v/r.
  EXPECT_NEAR(c.update(0, Eigen::Vector3d::Zero(), ex, Eigen::Vector3d::Zero(),
                       Eigen::Vector3d(0.5, 0, 0), true, 0.01),
              0.5 / g.radius, 1e-12);
  // 10 cm behind for a long time: the integral stops at its limit.
  double cmd = 0.0;
  for (int k = 0; k < 1000; ++k)
    cmd = c.update(1, Eigen::Vector3d::Zero(), ex, Eigen::Vector3d(0.1, 0, 0),
                   Eigen::Vector3d::Zero(), true, 0.01);
  EXPECT_NEAR(c.integral(1), 0.3, 1e-12);
  EXPECT_NEAR(cmd, (2.0 * 0.1 + 1.0 * (0.3 + 0.001)) / g.radius, 1e-3);
  // Lateral errors do not drive the wheel: only e_x counts.
  EXPECT_NEAR(c.update(2, Eigen::Vector3d::Zero(), ex, Eigen::Vector3d(0, 0.5, 0),
                       Eigen::Vector3d::Zero(), true, 0.01),
              0.0, 1e-12);
}

TEST(WheelSpeedController, StopsIntegratingWhileTheRimOutrunsTheGround) {
  WheelSpeedGains g;
  g.radius = heap().wheelRadius();
  g.kp = 1.0;
  g.ki = 1.0;
  g.integral_limit = 1.0;
  g.slip_freeze = 0.2;
  WheelSpeedController c(g), blind(g);
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), o = Eigen::Vector3d::Zero(),
                        behind(0.1, 0, 0);
  // 10 cm behind on ground that does not move: the integral grows until the rim would run
  // 0.2 m/s ahead of the ground (kp e + ki ∫e = 0.2 m/s), then holds.
  double cmd = 0.0;
  for (int k = 0; k < 2000; ++k) cmd = c.update(0, o, ex, behind, o, true, 0.01, 1.0, 0.0);
  EXPECT_NEAR(cmd * g.radius, 0.2, 0.002);
  EXPECT_NEAR(c.integral(0), 0.1, 0.002);
  // Without the ground's speed it integrates to its clamp, as before.
  for (int k = 0; k < 2000; ++k) blind.update(0, o, ex, behind, o, true, 0.01);
  EXPECT_NEAR(blind.integral(0), 1.0, 1e-12);
  // Ground that follows the rim: integrating again.
  const double held = c.integral(0);
  c.update(0, o, ex, behind, o, true, 0.01, 1.0, cmd * g.radius);
  EXPECT_NEAR(c.integral(0), held + 0.1 * 0.01, 1e-12);
  // A rim outrunning the ground against the error is not frozen: integrating brings it back.
  WheelSpeedController ahead(g);
  for (int k = 0; k < 100; ++k)
    ahead.update(1, o, ex, -behind, Eigen::Vector3d(0.5, 0, 0), true, 0.01, 1.0, 0.0);
  EXPECT_NEAR(ahead.integral(1), -0.1, 1e-9);
}

TEST(WheelSpeedController, WhileSlidingKeepsAStanceRimWithinTheSlipLimitOfItsGroundSpeed) {
  WheelSpeedGains g;
  g.radius = heap().wheelRadius();
  g.kp = 4.0;
  g.ki = 0.0;
  g.slip_limit = 0.3;
  g.slip_limit_ratio = 0.2;
  WheelSpeedController c(g);
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), o = Eigen::Vector3d::Zero();
  const Eigen::Vector3d ahead_1m(1.0, 0, 0), v_ref(0.5, 0, 0);
  // A metre behind: kp alone asks 4.5 m/s of the rim (beyond the 2.8 m/s motor limit). On ground
  // moving at 0.1 m/s it gets 0.1 + 0.3 + 0.2 × 0.5 = 0.5 m/s.
  EXPECT_NEAR(c.update(0, o, ex, ahead_1m, v_ref, true, 0.01, 1.0, 0.1, true) * g.radius, 0.5,
              1e-12);
  // Braking: a metre ahead of a standing reference on ground at 0.5 m/s, the rim is held at most
  // 0.3 m/s behind it (not driven backwards into a skid).
  EXPECT_NEAR(c.update(1, o, ex, -ahead_1m, o, true, 0.01, 1.0, 0.5, true) * g.radius, 0.2, 1e-12);
  // Within the band the PI is untouched; without a ground speed, or lifted, nothing is limited.
  const Eigen::Vector3d behind_5cm(0.05, 0, 0);
  EXPECT_NEAR(c.update(2, o, ex, behind_5cm, v_ref, true, 0.01, 1.0, 0.5, true) * g.radius, 0.7,
              1e-12);
  EXPECT_NEAR(
      c.update(3, o, ex, ahead_1m, o, true, 0.01, 1.0, std::numeric_limits<double>::quiet_NaN()) *
          g.radius,
      g.speed_limit * g.radius, 1e-12);
  EXPECT_NEAR(c.update(3, o, ex, o, v_ref, false, 0.01, 1.0, 0.0, true) * g.radius, 0.5, 1e-12);
  // Not sliding, the spin is the PI's: the metre behind asks the motor's limit.
  EXPECT_NEAR(c.update(0, o, ex, ahead_1m, v_ref, true, 0.01, 1.0, 0.1, false) * g.radius,
              g.speed_limit * g.radius, 1e-12);
}

TEST(WheelSpeedController, SlidingIsTheGroundSlipAcrossTheWheelNotAlongIt) {
  const Eigen::Vector3d ex(std::cos(0.6), std::sin(0.6), 0.0);  // a crab-steered wheel
  const Eigen::Vector2d along = 0.3 * ex.head<2>(),
                        across(-0.06 * std::sin(0.6), 0.06 * std::cos(0.6));
  EXPECT_FALSE(slidesAcross(ex, along, 0.05));  // 0.3 m/s along it: not sliding
  EXPECT_TRUE(slidesAcross(ex, along + across, 0.05));
  EXPECT_FALSE(slidesAcross(ex, along + across, 0.07));
  EXPECT_FALSE(
      slidesAcross(ex, Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()), 0.05));
  EXPECT_FALSE(slidesAcross(Eigen::Vector3d::UnitZ(), across, 0.05));
}

TEST(WheelSpeedController, PushesCommandsPastTheValvesDeadBandAndNotAtStandstill) {
  WheelSpeedGains g;
  g.radius = heap().wheelRadius();
  g.kp = 0.0;
  g.ki = 0.0;
  g.dead_band = 0.08;
  g.dead_band_width = 0.05;
  WheelSpeedController c(g);
  WheelSpeedGains plain_gains = g;
  plain_gains.dead_band = 0.0;
  WheelSpeedController plain(plain_gains);
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), o = Eigen::Vector3d::Zero();
  const auto cmd = [&](WheelSpeedController& w, double v, bool stance = true) {
    return w.update(0, o, ex, o, Eigen::Vector3d(v, 0, 0), stance, 0.01);
  };
  const double push = 0.08 * g.speed_limit;  // 0.356 rad/s
  // The planned speed plus the band, faded by tanh(ω / width): either way, in stance and in swing;
  // past a few widths it is the whole band.
  for (double v : {0.2, -0.2, 0.02})
    for (bool stance : {true, false}) {
      const double w = cmd(plain, v, stance);
      const double rolling = std::min(1.0, std::abs(w) / 0.05);  // the plan's own speed: w here
      EXPECT_NEAR(cmd(c, v, stance), w + rolling * push * std::tanh(w / 0.05), 1e-12) << v;
    }
  EXPECT_NEAR(cmd(c, 0.2) - cmd(plain, 0.2), push, 1e-5);
  // At standstill nothing; near it a continuous, odd ramp (no jump between ±push).
  EXPECT_EQ(cmd(c, 0.0), 0.0);
  const double tiny = 1e-4 * g.radius;  // 1e-4 rad/s planned
  EXPECT_GT(cmd(c, tiny), 0.0);
  EXPECT_LT(cmd(c, tiny), 0.01);
  EXPECT_NEAR(cmd(c, -tiny), -cmd(c, tiny), 1e-12);
  // A wheel the plan holds still is not pushed: its position correction stays as the PI makes it.
  WheelSpeedGains pi = g;
  pi.kp = 2.0;
  WheelSpeedGains pi_plain = pi;
  pi_plain.dead_band = 0.0;
  WheelSpeedController held(pi), held_plain(pi_plain);
  const Eigen::Vector3d behind(0.05, 0, 0);
  EXPECT_EQ(held.update(0, o, ex, behind, o, true, 0.01),
            held_plain.update(0, o, ex, behind, o, true, 0.01));
  // Never beyond the drive's limit.
  EXPECT_LE(cmd(c, 0.99 * g.speed_limit * g.radius), g.speed_limit);
}

/// The machine standing at the nominal posture, 0.9 m up, on a straight drive's plan sampled at
/// `t`: what the encoders and the estimator would say, and the plan's point.
struct StandingTick {
  Eigen::VectorXd q;
  interface::ReferencePoint p;
  interface::Measurement meas;
  interface::EstimatedState state;
  explicit StandingTick(double t) : q(heap().nominalConfiguration()), p(heap()), meas(heap()) {
    const model::Model& m = heap();
    q[2] = 0.9;
    straightDriveReference(m, q, StraightDrive{}, 5.0, 0.01).sample(t, p);
    for (const model::Joint& j : m.joints()) {
      meas.joint_position[j.index] = q[j.q_index];
      meas.joint_velocity[j.index] = 0.0;
    }
    state.position = q.head<3>();
    state.valid = true;
  }
};

TEST(Controller, FeedsTheViscousFrictionForwardAndMakesUpForTheValvesPressureDrop) {
  // One tick, the plan moving BOOM (stance: no swing damping on it) and LF_HFE: the viscous
  // feed-forward adds b·q̇_ref; the flow compensation then divides a torque along the motion by
  // 1 − (q̇_ref/v_max)² and leaves one against it.
  const model::Model& m = heap();
  StandingTick tick(0.0);
  interface::ReferencePoint& p = tick.p;
  const model::Joint& boom = m.joint(m.jointId("BOOM"));
  const model::Joint& hfe = m.joint(m.jointId("LF_HFE"));
  p.u[boom.u_index] = -0.1;  // lifting: along the torque that holds the arm up
  p.u[hfe.u_index] = -0.2;
  const auto command = [&](double viscous, double max_gain) {
    ControllerConfig c = config();
    c.friction_feedforward.viscous = {{"BOOM", viscous}, {"HFE", viscous}};
    c.flow_compensation.max_gain = max_gain;
    WbcController ctl(m, c);
    interface::Command out(m);
    ctl.tick(tick.meas, tick.state, p, 0.0, out);
    return std::pair{out.value[m.jointId("BOOM")], out.value[m.jointId("LF_HFE")]};
  };
  const auto [boom0, hfe0] = command(0.0, 1.0);
  const auto [boom_b, hfe_b] = command(5000.0, 1.0);
  EXPECT_NEAR(boom_b - boom0, 5000.0 * -0.1, 1e-6);
  EXPECT_NEAR(hfe_b - hfe0, 5000.0 * -0.2, 1e-6);
  const auto [boom_f, hfe_f] = command(5000.0, 4.0);
  for (const auto& [plain, compensated, v, vmax] :
       {std::tuple{boom_b, boom_f, -0.1, boom.limits.velocity},
        std::tuple{hfe_b, hfe_f, -0.2, hfe.limits.velocity}}) {
    const double factor = plain * v > 0.0 ? 1.0 - (v / vmax) * (v / vmax) : 1.0;
    EXPECT_NEAR(compensated, plain / factor, 1e-6 * std::abs(plain)) << v;
  }
  EXPECT_LT(boom_f, 1.05 * boom_b);  // lifting, the torque along the motion: compensated
  RecordProperty("boom_torque_plain", std::to_string(boom_b));
  RecordProperty("lf_hfe_torque_plain", std::to_string(hfe_b));
}

TEST(Controller, NeverReadsAWheelSpeed) {
  // The same tick with the wheels' (non-existent) encoder channels NaN or full of garbage gives
  // the same command: nothing reads them.
  const model::Model& m = heap();
  StandingTick tick(2.0);
  const interface::ReferencePoint& p = tick.p;
  interface::Measurement& meas = tick.meas;
  const interface::EstimatedState& s = tick.state;
  interface::Command a(m), b(m);
  for (const char* leg : interface::kLegNames) {
    const int w = m.jointId(std::string(leg) + "_WHEEL");
    meas.joint_position[w] = meas.joint_velocity[w] = std::nan("");
  }
  WbcController c1(m, config());
  c1.tick(meas, s, p, 2.0, a);
  for (const char* leg : interface::kLegNames) {
    const int w = m.jointId(std::string(leg) + "_WHEEL");
    meas.joint_position[w] = 123.0;
    meas.joint_velocity[w] = -45.0;
  }
  WbcController c2(m, config());
  c2.tick(meas, s, p, 2.0, b);
  EXPECT_EQ(a.value, b.value);
  EXPECT_TRUE(a.value.allFinite());
}

}  // namespace
}  // namespace walkex::control
