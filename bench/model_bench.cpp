// Model algorithms on HEAP (n_u = 29): what one controller tick asks of the model library.
// Run: ./walkex bench Model   (or build/release/bench/walkex_bench --benchmark_filter=...)
#include <random>

#include <benchmark/benchmark.h>

#include "walkex/model/center_of_mass.hpp"
#include "walkex/model/configuration.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/model/rnea.hpp"

namespace walkex::model {
namespace {

struct Fixture {
  Fixture()
      : model(loadModel(defaultUrdfPath(), defaultMachinePath())), data(model), J(6, model.nu()) {
    std::mt19937 rng(1);
    q = randomConfiguration(model, rng);
    u = Eigen::VectorXd::Random(model.nu()) * 0.5;
    for (const char* f :
         {"LF_WHEEL_CENTER", "RF_WHEEL_CENTER", "LH_WHEEL_CENTER", "RH_WHEEL_CENTER", "SHOVEL"})
      frames.push_back(model.frameId(f));
  }
  Model model;
  Data data;
  Matrix6Xd J;
  Eigen::VectorXd q, u;
  std::vector<int> frames;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_ForwardKinematics(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    forwardKinematics(f.model, f.data, f.q, f.u);
    benchmark::DoNotOptimize(f.data.p_frame.data());
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_FrameJacobians5(benchmark::State& state) {
  Fixture& f = fixture();
  forwardKinematics(f.model, f.data, f.q, f.u);
  for (auto _ : state) {
    for (int fr : f.frames) {
      frameJacobian(f.model, f.data, fr, ReferenceFrame::kWorldAligned, f.J);
      benchmark::DoNotOptimize(f.J.data());
    }
  }
}
BENCHMARK(BM_FrameJacobians5);

void BM_Crba(benchmark::State& state) {
  Fixture& f = fixture();
  forwardKinematics(f.model, f.data, f.q);
  for (auto _ : state) {
    massMatrix(f.model, f.data);
    benchmark::DoNotOptimize(f.data.M.data());
  }
}
BENCHMARK(BM_Crba);

void BM_NonlinearEffects(benchmark::State& state) {
  Fixture& f = fixture();
  forwardKinematics(f.model, f.data, f.q, f.u);
  for (auto _ : state) {
    nonlinearEffects(f.model, f.data);
    benchmark::DoNotOptimize(f.data.h.data());
  }
}
BENCHMARK(BM_NonlinearEffects);

void BM_Rnea(benchmark::State& state) {
  Fixture& f = fixture();
  const Eigen::VectorXd ud = Eigen::VectorXd::Random(f.model.nu());
  for (auto _ : state) {
    rnea(f.model, f.data, f.q, f.u, ud);
    benchmark::DoNotOptimize(f.data.tau.data());
  }
}
BENCHMARK(BM_Rnea);

/// One controller tick's model update: FK with velocities, five frame Jacobians and their
/// bias accelerations, the mass matrix, nonlinear effects, and the CoM Jacobian.
void BM_ModelTickUpdate(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    forwardKinematics(f.model, f.data, f.q, f.u);
    for (int fr : f.frames) {
      frameJacobian(f.model, f.data, fr, ReferenceFrame::kWorldAligned, f.J);
      benchmark::DoNotOptimize(f.J.data());
      benchmark::DoNotOptimize(
          frameBiasAcceleration(f.model, f.data, fr, ReferenceFrame::kWorldAligned));
    }
    massMatrix(f.model, f.data);
    nonlinearEffects(f.model, f.data);
    centerOfMassJacobian(f.model, f.data);
    benchmark::DoNotOptimize(f.data.M.data());
    benchmark::DoNotOptimize(f.data.h.data());
  }
}
BENCHMARK(BM_ModelTickUpdate);

}  // namespace
}  // namespace walkex::model
