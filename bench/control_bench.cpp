// One controller tick (assemble state, WBC solve, impedance, IK, wheel loop, mixer) on the
// standing and the driving reference; the same work `walkex run` times per tick.
#include <benchmark/benchmark.h>

#include "walkex/control/controller.hpp"
#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/model/load.hpp"

namespace {

using namespace walkex;

struct Fixture {
  model::Model model = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  control::ControllerConfig config =
      control::loadControllerConfig(control::defaultControllerPath());
};

Fixture& fx() {
  static Fixture f;
  return f;
}

void tickLoop(benchmark::State& state, const interface::Reference& ref) {
  const model::Model& m = fx().model;
  control::WbcController c(m, fx().config);
  interface::Measurement meas(m);
  interface::EstimatedState s;
  interface::ReferencePoint p(m);
  interface::Command cmd(m);
  double t = 0.0;
  for (auto _ : state) {
    ref.sample(t, p);
    // The measurement follows the reference with a small offset, so every task has work.
    for (const model::Joint& j : m.joints()) {
      meas.joint_position[j.index] = p.q[j.q_index] + 1e-3;
      meas.joint_velocity[j.index] = p.u[j.u_index];
    }
    s.position = p.q.head<3>() + Eigen::Vector3d(0.01, -0.01, 0.005);
    s.orientation = model::baseQuaternion(p.q);
    s.linear_velocity = p.u.head<3>();
    s.angular_velocity = p.u.segment<3>(3);
    c.tick(meas, s, p, t, cmd);
    benchmark::DoNotOptimize(cmd.value.data());
    t += 0.01;
    if (t > ref.endTime()) t = 0.0;
  }
}

void BM_ControllerTickStance(benchmark::State& state) {
  Eigen::VectorXd q = fx().model.nominalConfiguration();
  q[2] = 0.9;
  tickLoop(state, control::standReference(fx().model, q, 10.0, 0.01));
}
BENCHMARK(BM_ControllerTickStance)->Unit(benchmark::kMicrosecond);

void BM_ControllerTickDriving(benchmark::State& state) {
  Eigen::VectorXd q = fx().model.nominalConfiguration();
  q[2] = 0.9;
  control::StraightDrive d;
  d.start_delay = 0.0;
  tickLoop(state, control::straightDriveReference(fx().model, q, d, 12.0, 0.01));
}
BENCHMARK(BM_ControllerTickDriving)->Unit(benchmark::kMicrosecond);

}  // namespace
