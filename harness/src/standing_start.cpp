#include "walkex/harness/standing_start.hpp"

#include <string>

#include "walkex/interface/reference.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/twin/simulation.hpp"

namespace walkex::harness {

StandingStart settleStanding(const model::Model& model, const terrain::Terrain& t, double wheel_radius) {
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
  twin::Simulation sim(model, t);
  sim.setState(s.q_dropped, Eigen::VectorXd::Zero(model.nu()));
  model::massMatrix(model, data);
  Eigen::VectorXd qs, us;
  s.efforts = Eigen::VectorXd::Zero(model.nJoints());
  for (int k = 0; k < 2000; ++k) {
    sim.state(qs, us);
    for (const model::Joint& j : model.joints()) {
      const double mkk = data.M(j.u_index, j.u_index);
      s.efforts[j.u_index - 6] = 1600.0 * mkk * (s.q_dropped[j.q_index] - qs[j.q_index]) - 80.0 * mkk * us[j.u_index];
    }
    sim.setJointEfforts(s.efforts);
    sim.step();
  }
  sim.state(qs, us);
  s.q = qs;
  return s;
}

}  // namespace walkex::harness
