// The Bullet twin against our own model: where it puts every link, how it moves in free flight,
// and the machine standing on firm ground.
#include <cmath>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "../model/model_fixtures.hpp"
#include "walkex/model/configuration.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/model/rnea.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/simulation.hpp"

namespace walkex::twin {
namespace {

using model::test::heap;

const terrain::Terrain& flatFirm() {
  static const terrain::Terrain t = terrain::generate(
      terrain::loadTerrainSpec(std::string(WALKEX_ASSETS_DIR) + "/terrain/flat_firm.yaml"), 1);
  return t;
}

/// u consistent with the model (mimics follow masters by construction of u).
Eigen::VectorXd randomVelocity(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 0.5);
  Eigen::VectorXd u(heap().nu());
  for (int i = 0; i < u.size(); ++i) u[i] = n(rng);
  return u;
}

TEST(Simulation, EveryLinkSitsWhereOurKinematicsPutsIt) {
  const model::Model& m = heap();
  Simulation sim(m, flatFirm());
  model::Data data(m);
  std::mt19937 rng(3);
  for (int c = 0; c < 10; ++c) {
    const Eigen::VectorXd q = model::randomConfiguration(m, rng);
    sim.setState(q, Eigen::VectorXd::Zero(m.nu()));
    model::forwardKinematics(m, data, q);
    for (int i = 0; i < m.nBodies(); ++i) {
      const Eigen::Vector3d com = data.p_world[i] + data.R_world[i] * m.body(i).com;
      EXPECT_LE((sim.bulletCenterOfMass(i) - com).norm(), 1e-9) << m.body(i).name;
      const Eigen::Matrix3d R = data.R_world[i] * sim.principalAxes(i);
      EXPECT_LE((sim.bulletPrincipalFrame(i) - R).norm(), 1e-9) << m.body(i).name;
    }
    EXPECT_LE(sim.mimicError(), 1e-12);
  }
}

TEST(Simulation, StateRoundTrips) {
  const model::Model& m = heap();
  Simulation sim(m, flatFirm());
  std::mt19937 rng(5);
  const Eigen::VectorXd q = model::randomConfiguration(m, rng), u = randomVelocity(rng);
  sim.setState(q, u);
  Eigen::VectorXd q2, u2;
  sim.state(q2, u2);
  EXPECT_LE((q2 - q).norm(), 1e-12);
  EXPECT_LE((u2 - u).norm(), 1e-12);
}

TEST(Simulation, FreeFlightStepIsOurForwardDynamicsExactly) {
  // No mimic, high above the ground, random state and efforts: one short step's velocity change
  // is dt · M⁻¹(τ − h) of our model (Bullet's ABA against our CRBA + RNEA).
  const model::Model m =
      model::buildModel(model::test::heapWithoutMimics(), "heap-without-mimics.urdf", nullptr);
  SimulationOptions opt;
  opt.physics_rate = 1e5;
  Simulation sim(m, flatFirm(), opt);
  model::Data data(m);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 2e4);
  for (int c = 0; c < 5; ++c) {
    Eigen::VectorXd q = model::randomConfiguration(m, rng);
    q[2] = 50.0;
    std::normal_distribution<double> nv(0.0, 0.5);
    Eigen::VectorXd u(m.nu()), tau = Eigen::VectorXd::Zero(m.nu()), efforts(m.nJoints());
    for (int i = 0; i < m.nu(); ++i) u[i] = nv(rng);
    for (int j = 0; j < m.nJoints(); ++j) tau[6 + j] = efforts[j] = n(rng);
    sim.setState(q, u);
    sim.setJointEfforts(efforts);
    sim.step();
    Eigen::VectorXd q1, u1;
    sim.state(q1, u1);
    model::forwardKinematics(m, data, q, u);
    model::massMatrix(m, data);
    model::nonlinearEffects(m, data);
    const Eigen::VectorXd ud = data.M.lu().solve(tau - data.h);
    EXPECT_LE(((u1 - u) / sim.timeStep() - ud).norm() / ud.norm(), 1e-9) << "configuration " << c;
    EXPECT_FALSE(sim.wheelContact(0).in_contact);
  }
}

TEST(Simulation, FreeFlightWithParallelogramsFollowsOurReducedDynamics) {
  // HEAP itself for 0.1 s at 1 kHz against semi-implicit Euler on our reduced model (mimics exact
  // in it). Bullet integrates positions before the mimic projection, so the two differ by O(dt)
  // per unit time: measured 1e-5…6e-5 in velocity and ≤ 1e-3 in configuration here.
  const model::Model& m = heap();
  SimulationOptions opt;  // random states run into the joints' limits, which our model lacks
  opt.end_stops.enabled = false;
  Simulation sim(m, flatFirm(), opt);
  model::Data data(m);
  std::mt19937 rng(11);
  for (int c = 0; c < 3; ++c) {
    Eigen::VectorXd q = model::randomConfiguration(m, rng);
    q[2] = 50.0;
    const Eigen::VectorXd u0 = randomVelocity(rng);
    sim.setState(q, u0);
    sim.setJointEfforts(Eigen::VectorXd::Zero(m.nJoints()));
    Eigen::VectorXd qo = q, uo = u0, qn(m.nq());
    double worst_mimic = 0.0;
    for (int k = 0; k < 100; ++k) {
      sim.step();
      worst_mimic = std::max(worst_mimic, sim.mimicError());
      model::forwardKinematics(m, data, qo, uo);
      model::massMatrix(m, data);
      model::nonlinearEffects(m, data);
      uo += sim.timeStep() * data.M.lu().solve(-data.h);
      model::integrate(m, qo, uo, sim.timeStep(), qn);
      qo = qn;
    }
    Eigen::VectorXd qb, ub, dq(m.nu());
    sim.state(qb, ub);
    model::difference(m, qo, qb, dq);
    EXPECT_LE((ub - uo).norm() / uo.norm(), 5e-4) << "configuration " << c;
    EXPECT_LE(dq.norm(), 5e-3) << "configuration " << c;
    EXPECT_LE(worst_mimic, 1e-12) << "configuration " << c;
  }
}

/// The joint hold every test uses: PD to a posture with gains from the mass matrix's diagonal
/// (40 rad/s, critically damped); optionally the wheels held at a spin instead of an angle.
struct JointHold {
  explicit JointHold(const Eigen::VectorXd& posture)
      : target(posture), kp(heap().nJoints()), kd(heap().nJoints()) {
    const model::Model& m = heap();
    model::Data data(m);
    model::forwardKinematics(m, data, posture);
    model::massMatrix(m, data);
    for (int j = 0; j < m.nJoints(); ++j) {
      kp[j] = 1600.0 * data.M(6 + j, 6 + j);
      kd[j] = 80.0 * data.M(6 + j, 6 + j);
    }
  }
  /// One step of the hold: efforts from the simulation's state, then the physics step.
  void step(Simulation& sim, std::optional<double> wheel_spin = std::nullopt) {
    const model::Model& m = heap();
    sim.state(qs, us);
    efforts.resize(m.nJoints());
    for (int j = 0; j < m.nJoints(); ++j) {
      const auto& jt = m.joint(j);
      efforts[j] = wheel_spin && jt.name.ends_with("_WHEEL")
                       ? kd[j] * (*wheel_spin - us[jt.u_index])
                       : kp[j] * (target[jt.q_index] - qs[jt.q_index]) - kd[j] * us[jt.u_index];
    }
    sim.setJointEfforts(efforts);
    sim.step();
  }
  Eigen::VectorXd target, kp, kd, qs, us, efforts;
};

/// The nominal posture with the base origin at (x, y) and the wheels 1 cm into flat ground.
Eigen::VectorXd standingStart(double x, double y) {
  const model::Model& m = heap();
  model::Data data(m);
  Eigen::VectorXd q = m.nominalConfiguration();
  model::forwardKinematics(m, data, q);
  q[0] = x;
  q[1] = y;
  q[2] = -data.p_frame[m.frameId("LF_WHEEL_CENTER")].z() + 0.6296 - 0.01;
  return q;
}

TEST(Simulation, StandsOnFirmGroundUnderAJointHold) {
  // The wheels hold their angle too: a hydraulic motor commanded to zero speed is locked.
  const model::Model& m = heap();
  Simulation sim(m, flatFirm());
  const Eigen::VectorXd q = standingStart(0.0, 0.0);
  sim.setState(q, Eigen::VectorXd::Zero(m.nu()));
  JointHold hold(q);
  double worst_mimic = 0.0;
  for (int k = 0; k < 3000; ++k) {
    hold.step(sim);
    worst_mimic = std::max(worst_mimic, sim.mimicError());
  }
  Eigen::VectorXd qs, us;
  sim.state(qs, us);
  double vertical = 0.0;
  for (int w = 0; w < Simulation::kWheels; ++w) {
    ASSERT_TRUE(sim.wheelContact(w).in_contact) << w;
    vertical += sim.wheelContact(w).force.z();
  }
  const double weight = m.totalMass() * 9.81;
  EXPECT_NEAR(vertical / weight, 1.0, 0.01);
  EXPECT_LT(us.head<3>().norm(), 1e-3);  // base speed after 3 s
  RecordProperty("vertical_over_weight", std::to_string(vertical / weight));
  RecordProperty("base_speed_mps", std::to_string(us.head<3>().norm()));
  EXPECT_LT(worst_mimic, 1e-3);  // PARALLEL = −HFE while it settled
  EXPECT_FALSE(sim.crashed());   // only the wheels touch the ground
  RecordProperty("sinkage_lf_m", std::to_string(sim.wheelContact(0).sinkage));
}

/// Stands the machine for `seconds` under the joint hold, the base origin at (x, y).
Eigen::VectorXd standFor(Simulation& sim, double x, double y, double seconds) {
  const Eigen::VectorXd q = standingStart(x, y);
  sim.setState(q, Eigen::VectorXd::Zero(heap().nu()));
  JointHold hold(q);
  const int steps = static_cast<int>(seconds / sim.timeStep());
  for (int k = 0; k < steps; ++k) hold.step(sim);
  Eigen::VectorXd qs, us;
  sim.state(qs, us);
  return us;
}

TEST(Simulation, SinksIntoMudAsBekkerPredicts) {
  // All four wheels on flat_mud's clay ellipse (centre (8, 0), semi-axes 4 × 3 m).
  const model::Model& m = heap();
  const terrain::Terrain mud =
      terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_mud.yaml")), 1);
  Simulation sim(m, mud);
  const Eigen::VectorXd u = standFor(sim, 7.9, 0.0, 4.0);
  EXPECT_LT(u.head<3>().norm(), 2e-3);
  const WheelGeometry& wheel = sim.wheelGeometry();
  EXPECT_EQ(wheel.radius, m.wheelRadius());
  double total = 0.0, mean_sinkage = 0.0;
  for (int w = 0; w < Simulation::kWheels; ++w) {
    const WheelContact& c = sim.wheelContact(w);
    ASSERT_TRUE(c.in_contact);
    const terrain::SoilParameters& soil = mud.soil.at(c.point.x(), c.point.y());
    ASSERT_EQ(soil.n, 0.5) << "wheel " << w << " is not in the mud";
    EXPECT_NEAR(c.sinkage / bekkerStaticSinkage(wheel, soil, c.normal_force), 1.0, 0.15) << w;
    total += c.normal_force;
    mean_sinkage += c.sinkage / 4;
  }
  const double weight = m.totalMass() * 9.81;
  EXPECT_NEAR(total / weight, 1.0, 0.01);
  // Independent of the measured loads: the mean sinkage against a quarter of the weight.
  EXPECT_NEAR(mean_sinkage / bekkerStaticSinkage(wheel, mud.soil.at(8, 0), weight / 4), 1.0, 0.15);
  RecordProperty("mean_sinkage_m", std::to_string(mean_sinkage));
}

TEST(Simulation, SameInputsGiveBitIdenticalRuns) {
  const model::Model& m = heap();
  Simulation a(m, flatFirm()), b(m, flatFirm());
  standFor(a, 0.0, 0.0, 1.0);
  standFor(b, 0.0, 0.0, 1.0);
  Eigen::VectorXd qa, ua, qb, ub;
  a.state(qa, ua);
  b.state(qb, ub);
  EXPECT_EQ(qa, qb);
  EXPECT_EQ(ua, ub);
  EXPECT_EQ(a.wheelContact(2).force, b.wheelContact(2).force);
}

TEST(Simulation, AMachineOnItsBackLandsOnItsCabinAndIsReportedCrashed) {
  // Upside down, 1.5 m above firm ground, joints unpowered: the cabin roof (≈ 1.8 m above BASE)
  // lands first and must carry the machine rather than let it through the ground.
  const model::Model& m = heap();
  Simulation sim(m, flatFirm());
  Eigen::VectorXd q = m.nominalConfiguration();
  q.segment<4>(3) << 1.0, 0.0, 0.0, 0.0;  // x y z w: half a turn about x
  q[2] = 1.8 + 1.5;
  sim.setState(q, Eigen::VectorXd::Zero(m.nu()));
  sim.setJointEfforts(Eigen::VectorXd::Zero(m.nJoints()));
  for (int k = 0; k < 4000; ++k) sim.step();
  Eigen::VectorXd qs, us;
  sim.state(qs, us);
  EXPECT_TRUE(sim.crashed());
  EXPECT_GT(sim.rigidContactPoints(), 0);
  EXPECT_GT(qs[2], 1.5);  // resting on the cabin, not sunk into the terrain
  EXPECT_LT(us.head<3>().norm(), 0.05);
}

/// HEAP in free flight (nothing touches it) at the nominal posture, at rest.
Simulation floating(const model::Model& m, bool end_stops) {
  SimulationOptions opt;
  opt.end_stops.enabled = end_stops;
  Simulation sim(m, flatFirm(), opt);
  Eigen::VectorXd q = m.nominalConfiguration();
  q[2] = 50.0;
  sim.setState(q, Eigen::VectorXd::Zero(m.nu()));
  return sim;
}

TEST(Simulation, AJointPushedPastItsLimitRestsOnItsEndStop) {
  // Half its effort limit turns LF_STEER against its upper limit for 2 s in free flight. The stop
  // holds it where its spring balances the torque (τ / k, k = ω² I about the joint's smallest
  // inertia) and carries the torque; without stops the joint turns on far past the limit.
  const model::Model& m = heap();
  const model::Joint& j = m.joint(m.jointId("LF_STEER"));
  Eigen::VectorXd efforts = Eigen::VectorXd::Zero(m.nJoints());
  const double tau = 0.5 * j.limits.effort;
  efforts[j.index] = tau;
  double passed[2] = {0.0, 0.0};
  for (const bool stops : {true, false}) {
    Simulation sim = floating(m, stops);
    sim.setJointEfforts(efforts);
    Eigen::VectorXd q, u;
    for (int k = 0; k < 2000; ++k) {
      sim.step();
      sim.state(q, u);
      passed[stops] = std::max(passed[stops], q[j.q_index] - j.limits.upper);
    }
    if (!stops) continue;
    const SimulationOptions defaults;
    const double k =
        model::lightestJointInertias(m)[j.index] * std::pow(defaults.end_stops.omega, 2);
    EXPECT_NEAR(q[j.q_index] - j.limits.upper, tau / k, 0.1 * tau / k);
    RecordProperty("steer_at_rest_past_limit_rad", std::to_string(q[j.q_index] - j.limits.upper));
    EXPECT_NEAR(sim.endStopEfforts()[j.index], -tau, 0.05 * tau);
    EXPECT_LT(std::abs(u[j.u_index]), 1e-3);
  }
  EXPECT_LT(passed[1], 0.05);  // it arrives at speed: measured 0.035 rad past at most
  EXPECT_GT(passed[0], 0.5);
  RecordProperty("steer_past_limit_rad", std::to_string(passed[1]));
}

TEST(Simulation, AnEndStopPushesButNeverPulls) {
  // TELE 2 mm past its lower stop (fully retracted) but leaving it at 1 m/s: the spring would
  // push it out, the damping more than cancels that, and a stop that pulled would brake it.
  const model::Model& m = heap();
  const model::Joint& j = m.joint(m.jointId("TELE"));
  Simulation sim = floating(m, true);
  Eigen::VectorXd q, u;
  sim.state(q, u);
  q[j.q_index] = j.limits.lower - 0.002;
  u[j.u_index] = 1.0;
  sim.setState(q, u);
  sim.setJointEfforts(Eigen::VectorXd::Zero(m.nJoints()));
  sim.step();
  EXPECT_EQ(sim.endStopEfforts()[j.index], 0.0);
  // At rest there, it is pushed out.
  u[j.u_index] = 0.0;
  sim.setState(q, u);
  sim.step();
  EXPECT_GT(sim.endStopEfforts()[j.index], 0.0);
  // Within every limit (the nominal posture), no stop acts.
  Simulation rest = floating(m, true);
  rest.setJointEfforts(Eigen::VectorXd::Zero(m.nJoints()));
  rest.step();
  const model::Joint& steer = m.joint(m.jointId("LF_STEER"));
  EXPECT_EQ(rest.endStopEfforts()[steer.index], 0.0);
}

TEST(Simulation, DrivesStraightWithEqualWheelSpeeds) {
  // The joint hold on everything but the wheels, which all get the same speed hold (1 m/s at the
  // rim after a 1 s ramp): 5 s on firm ground. Forward, and sideways by < 1 % of the distance.
  const model::Model& m = heap();
  Simulation sim(m, flatFirm());
  Eigen::VectorXd q = standingStart(0.0, 0.0);
  q[2] -= 0.009;  // start near the static sinkage
  sim.setState(q, Eigen::VectorXd::Zero(m.nu()));
  JointHold hold(q);
  for (int k = 0; k < 5000; ++k) hold.step(sim, std::min(1.0, k / 1000.0) / 0.6296);
  Eigen::VectorXd qs, us;
  sim.state(qs, us);
  const double forward = qs[0] - q[0], sideways = std::abs(qs[1] - q[1]);
  EXPECT_GT(forward, 3.0);  // ≈ 4.5 m at up to 1 m/s, less the wheels' slip
  EXPECT_LT(sideways, 0.01 * forward);
  EXPECT_NEAR(us[0], 1.0, 0.1);  // at speed
  RecordProperty("forward_m", std::to_string(forward));
  RecordProperty("sideways_m", std::to_string(sideways));
}

}  // namespace
}  // namespace walkex::twin
