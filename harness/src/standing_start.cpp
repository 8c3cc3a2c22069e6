#include "walkex/harness/standing_start.hpp"

#include <chrono>
#include <string>

#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/twin/simulation.hpp"

namespace walkex::harness {

StandingStart settleStanding(const model::Model& model, const terrain::Terrain& t) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double wheel_radius = model.wheelRadius();
  StandingStart s;
  model::Data data(model);
  s.q_dropped = model.nominalConfiguration();
  model::forwardKinematics(model, data, s.q_dropped);
  double lowest = -1e9;
  for (const char* w : interface::kLegNames) {
    const Eigen::Vector3d c = data.p_frame[model.frameId(std::string(w) + "_WHEEL_CENTER")];
    lowest = std::max(lowest, t.truth.height(c.x(), c.y()) - (c.z() - wheel_radius));
  }
  s.q_dropped[2] = lowest;

  // Stiff hold (1 kHz, no actuator dynamics): what it applies at rest is what the legs carry.
  // Settled once at the nominal posture, the base tilts by the wheels' unequal sinkage (≈ 0.2°);
  // the second settling holds the levelled posture found from the first.
  twin::Simulation sim(model, t);
  model::massMatrix(model, data);
  Eigen::VectorXd qs, us, target = s.q_dropped;
  s.efforts = Eigen::VectorXd::Zero(model.nJoints());
  for (int pass = 0; pass < 2; ++pass) {
    sim.setState(pass == 0 ? s.q_dropped : qs, Eigen::VectorXd::Zero(model.nu()));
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
    target = control::levelledConfiguration(model, qs);
  }
  s.q = qs;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return s;
}

}  // namespace walkex::harness
