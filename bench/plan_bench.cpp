// The planner's solve on one core from a standing start on flat ground: the crab drive (3 m
// forward, 2 m left) and the 30° step turn (LH, LF, RH, RF). Reports Ipopt's iterations and the time per iteration as counters.
#include <benchmark/benchmark.h>

#include "walkex/model/load.hpp"
#include "walkex/plan/planner.hpp"
#include "walkex/terrain/generate.hpp"

namespace {

using namespace walkex;

/// The machine standing on flat ground, and a planner for it.
struct Setup {
  model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  terrain::Terrain terrain = terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_firm.yaml")), 1);
  plan::Planner planner{m, terrain.map, plan::loadPlannerConfig(plan::defaultPlannerPath())};
  Eigen::VectorXd q0 = [this] {
    Eigen::VectorXd q = m.nominalConfiguration();
    q[2] = 0.86;
    return q;
  }();
};

/// Times `solve` (one plan per iteration); reports Ipopt's iterations and time per iteration.
template <class Solve>
void timePlans(benchmark::State& state, Solve solve) {
  int iterations = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const plan::Plan p = solve();
    if (!p.report.success) state.SkipWithError(p.report.status.c_str());
    iterations = p.report.iterations;
    seconds = p.report.solve_time_s;
  }
  state.counters["ipopt_iterations"] = iterations;
  state.counters["ms_per_iteration"] = iterations > 0 ? 1e3 * seconds / iterations : 0.0;
}

void BM_PlanDriveCrab(benchmark::State& state) {
  const Setup s;
  const plan::DriveGoal goal{s.q0[0] + 3.0, s.q0[1] + 2.0, 0.0};
  timePlans(state, [&] { return s.planner.drive(s.q0, goal); });
}
BENCHMARK(BM_PlanDriveCrab)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PlanStepTurn30(benchmark::State& state) {
  const Setup s;
  plan::StepGoal goal;
  goal.turn = 30.0 * M_PI / 180.0;
  timePlans(state, [&] { return s.planner.step(s.q0, goal); });
}
BENCHMARK(BM_PlanStepTurn30)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
