// The planner's solve on one core from a standing start on flat ground: the crab drive (3 m
// forward, 2 m left) and the 30° step turn (LH, LF, RH, RF). Reports Ipopt's iterations and the time per iteration as counters.
#include <benchmark/benchmark.h>

#include "walkex/model/load.hpp"
#include "walkex/plan/planner.hpp"
#include "walkex/terrain/generate.hpp"

namespace {

using namespace walkex;

void BM_PlanDriveCrab(benchmark::State& state) {
  const model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const terrain::Terrain terrain = terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_firm.yaml")), 1);
  const plan::Planner planner(m, terrain.map, plan::loadPlannerConfig(plan::defaultPlannerPath()));
  Eigen::VectorXd q0 = m.nominalConfiguration();
  q0[2] = 0.86;
  const plan::DriveGoal goal{q0[0] + 3.0, q0[1] + 2.0, 0.0};
  int iterations = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const plan::Plan p = planner.drive(q0, goal);
    if (!p.report.success) state.SkipWithError(p.report.status.c_str());
    iterations = p.report.iterations;
    seconds = p.report.solve_time_s;
  }
  state.counters["ipopt_iterations"] = iterations;
  state.counters["ms_per_iteration"] = iterations > 0 ? 1e3 * seconds / iterations : 0.0;
}
BENCHMARK(BM_PlanDriveCrab)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PlanStepTurn30(benchmark::State& state) {
  const model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const terrain::Terrain terrain = terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_firm.yaml")), 1);
  const plan::Planner planner(m, terrain.map, plan::loadPlannerConfig(plan::defaultPlannerPath()));
  Eigen::VectorXd q0 = m.nominalConfiguration();
  q0[2] = 0.86;
  plan::StepGoal goal;
  goal.turn = 30.0 * M_PI / 180.0;
  int iterations = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const plan::Plan p = planner.step(q0, goal);
    if (!p.report.success) state.SkipWithError(p.report.status.c_str());
    iterations = p.report.iterations;
    seconds = p.report.solve_time_s;
  }
  state.counters["ipopt_iterations"] = iterations;
  state.counters["ms_per_iteration"] = iterations > 0 ? 1e3 * seconds / iterations : 0.0;
}
BENCHMARK(BM_PlanStepTurn30)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
