#include "walkex/harness/standing_start.hpp"

#include <array>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "walkex/control/ground_normal.hpp"
#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/twin/simulation.hpp"

namespace walkex::harness {

namespace {

/// The wheel centres at q, each checked to lie over the terrain's truth.
std::array<Eigen::Vector3d, model::kLegs> wheelCenters(const model::Model& model,
                                                       const terrain::Terrain& t,
                                                       const Eigen::VectorXd& q) {
  model::Data data(model);
  model::forwardKinematics(model, data, q);
  std::array<Eigen::Vector3d, model::kLegs> c;
  for (int l = 0; l < model::kLegs; ++l) {
    const std::string w = model::kLegNames[l];
    c[l] = data.p_frame[model.frameId(w + "_WHEEL_CENTER")];
    if (!t.truth.contains(c[l].x(), c[l].y()))
      throw std::out_of_range("wheel " + w + " at (" + std::to_string(c[l].x()) + ", " +
                              std::to_string(c[l].y()) + ") m is off the terrain [" +
                              std::to_string(t.truth.x0()) + ", " + std::to_string(t.truth.xMax()) +
                              "] × [" + std::to_string(t.truth.y0()) + ", " +
                              std::to_string(t.truth.yMax()) + "] m");
  }
  return c;
}

/// The nominal posture `q` set down on the truth: the base tilted like the plane through the
/// ground under its wheels, then levelled as far as the legs reach (levelledConfiguration), so
/// that on a slope every wheel meets the ground at once instead of the machine falling onto its
/// downhill wheels and sliding; then lowered until its lowest wheel touches.
Eigen::VectorXd onTheGround(const model::Model& model, const terrain::Terrain& t, Eigen::VectorXd q,
                            double yaw) {
  std::array<Eigen::Vector3d, model::kLegs> ground = wheelCenters(model, t, q);
  for (Eigen::Vector3d& g : ground) g.z() = t.truth.height(g.x(), g.y());
  // (Four wheels of one machine always span an area: the fit is there.)
  const Eigen::Vector3d n = control::GroundNormal::fit(ground, {true, true, true, true})
                                .value_or(Eigen::Vector3d::UnitZ());
  const Eigen::Quaterniond tilt = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n);
  if (tilt.vec().norm() > 1e-9) {
    q.segment<4>(3) = (tilt * model::baseQuaternion(q)).normalized().coeffs();
    q = control::levelledConfiguration(model, q, yaw);
  }
  const auto placed = wheelCenters(model, t, q);
  double lowest = -1e9;
  for (int l = 0; l < model::kLegs; ++l)
    lowest = std::max(lowest, t.truth.height(placed[l].x(), placed[l].y()) -
                                  (placed[l].z() - model.wheelRadius(l)));
  q[2] += lowest;
  return q;
}

}  // namespace

StandingStart settleStanding(const model::Model& model, const terrain::Terrain& t,
                             const StartPose& pose) {
  const auto wall0 = std::chrono::steady_clock::now();
  StandingStart s;
  model::Data data(model);
  s.q_dropped = model.nominalConfiguration();
  s.q_dropped[0] = pose.x;
  s.q_dropped[1] = pose.y;
  if (pose.yaw != 0.0)  // (the identity's coefficients exactly, at the default heading)
    s.q_dropped.segment<4>(3) =
        Eigen::Quaterniond(Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ())).coeffs();
  s.q_dropped = onTheGround(model, t, s.q_dropped, pose.yaw);

  // Stiff hold (1 kHz, no actuator dynamics): what it applies at rest is what the legs carry.
  // Settled once at the nominal posture, the base tilts by the wheels' unequal sinkage (≈ 0.2°);
  // the second settling holds the levelled posture found from the first.
  twin::Simulation sim(model, t);
  model::forwardKinematics(model, data, s.q_dropped);
  model::massMatrix(model, data);
  Eigen::VectorXd qs, us, target = s.q_dropped;
  s.efforts = Eigen::VectorXd::Zero(model.nJoints());
  for (int pass = 0; pass < 2; ++pass) {
    sim.setState(pass == 0 ? s.q_dropped : qs, Eigen::VectorXd::Zero(model.nu()));
    if (pass > 0) sim.setSoilStates(s.soil);  // the tyres still hold what they held
    for (int k = 0; k < 2000; ++k) {
      sim.state(qs, us);
      for (const model::Joint& j : model.joints()) {
        const double mkk = data.M(j.u_index, j.u_index);
        s.efforts[j.index] =
            1600.0 * mkk * (target[j.q_index] - qs[j.q_index]) - 80.0 * mkk * us[j.u_index];
      }
      sim.setJointEfforts(s.efforts);
      sim.step();
    }
    sim.state(qs, us);
    s.soil = sim.soilStates();
    target = control::levelledConfiguration(model, qs);
  }
  s.q = qs;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return s;
}

}  // namespace walkex::harness
