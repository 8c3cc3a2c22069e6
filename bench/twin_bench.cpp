// One 1 kHz physics step of the twin: standing under a joint hold, and driving straight at
// 1 m/s (wheels spun by a speed hold). Real-time factor = 1 ms / the step's time.
#include <benchmark/benchmark.h>

#include "walkex/model/crba.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/simulation.hpp"

namespace walkex::twin {
namespace {

struct Rig {
  model::Model model = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  terrain::Terrain terrain =
      terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_firm.yaml")), 1);
  Simulation sim{model, terrain};
  Eigen::VectorXd q0, kp, kd, qs, us, efforts;
  double wheel_speed = 0.0;

  explicit Rig(double speed) : wheel_speed(speed / 0.6296) {
    model::Data data(model);
    q0 = model.nominalConfiguration();
    model::forwardKinematics(model, data, q0);
    q0[2] = -data.p_frame[model.frameId("LF_WHEEL_CENTER")].z() + 0.6296 - 0.019;
    model::massMatrix(model, data);
    kp.resize(model.nJoints());
    kd.resize(model.nJoints());
    for (int j = 0; j < model.nJoints(); ++j) {
      const double mkk = data.M(6 + j, 6 + j);
      kp[j] = mkk * 1600.0;
      kd[j] = mkk * 80.0;
    }
    sim.setState(q0, Eigen::VectorXd::Zero(model.nu()));
    efforts.resize(model.nJoints());
    for (int k = 0; k < 1000; ++k) step();  // settle
  }
  void step() {
    sim.state(qs, us);
    for (int j = 0; j < model.nJoints(); ++j) {
      const auto& jt = model.joint(j);
      const bool wheel = jt.name.ends_with("_WHEEL");
      efforts[j] = wheel ? kd[j] * (wheel_speed - us[jt.u_index])
                         : kp[j] * (q0[jt.q_index] - qs[jt.q_index]) - kd[j] * us[jt.u_index];
    }
    sim.setJointEfforts(efforts);
    sim.step();
  }
};

void runTwin(benchmark::State& state, double speed) {
  Rig rig(speed);
  for (auto _ : state) rig.step();
  state.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * rig.sim.timeStep(), benchmark::Counter::kIsRate);
}

void BM_TwinStepStanding(benchmark::State& state) { runTwin(state, 0.0); }
void BM_TwinStepDriving(benchmark::State& state) { runTwin(state, 1.0); }
BENCHMARK(BM_TwinStepStanding)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TwinStepDriving)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace walkex::twin
