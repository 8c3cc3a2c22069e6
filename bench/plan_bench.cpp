// The planner's solve on one core from a standing start on flat ground: the crab drive (3 m
// forward, 2 m left) and the 30° step turn (LH, LF, RH, RF). Reports as counters Ipopt's
// iterations (and of them those with the exact Hessian), the time per iteration,
// and the share of it in our own evaluations (costs, constraints and their derivatives; the rest
// is Ipopt and its linear solver) and, with our normal-equations KKT solver, the share in that
// solver.
#include <algorithm>
#include <initializer_list>
#include <vector>

#include <benchmark/benchmark.h>

#include "walkex/model/load.hpp"
#include "walkex/plan/constraints.hpp"
#include "walkex/plan/planner.hpp"
#include "walkex/plan/planner_diagnostics.hpp"
#include "walkex/terrain/generate.hpp"

namespace {

using namespace walkex;
namespace nlp = walkex::plan::nlp;

/// Which configuration the benchmarks' Arg picks: planner.yaml's (the exact Hessian from the
/// start, MUMPS), or the path it shipped before (docs/plan-decisions.md "Nodes and midpoints, and
/// the exact Hessian from the start"): the limited-memory method, then the Newton finish — the
/// drive's L-BFGS term inside one KKT matrix, stepping's KKT systems ours, its own inertia
/// correction, from three QP first-guess steps' primal solution.
enum Path { kShipped = 0, kNewtonFinish = 1 };

plan::PlannerConfig config(int path) {
  plan::PlannerConfig c = plan::loadPlannerConfig(plan::defaultPlannerPath());
  if (path == kNewtonFinish) {
    c.ipopt.hessian = "limited-memory";
    c.ipopt.drive.limited_memory_aug_solver = "extended";
    c.ipopt.drive.newton_after = 100;
    c.ipopt.drive.hessian_without =
        std::vector<std::string>{};  // its Newton phase: the whole Hessian
    c.ipopt.drive.hessian_multiplier_floors = std::map<std::string, double>{};
    c.ipopt.step.linear_solver = "normal-equations";
    c.ipopt.step.newton_after = 120;
    c.ipopt.step.newton_regularization.first = 1e-2;
    c.ipopt.step.newton_regularization.increase = 3.0;
    c.transcription.first_guess_qp_steps.step =
        3;  // from the QPs' primal solution: their multipliers would start the Newton phase
    c.transcription.first_guess_qp_multipliers.reset();
  }
  return c;
}

/// The machine standing on flat ground, and a planner for it.
struct Setup {
  explicit Setup(int path = kShipped) : planner(m, terrain.map, config(path)) {}
  model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  terrain::Terrain terrain =
      terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/flat_firm.yaml")), 1);
  plan::Planner planner;
  Eigen::VectorXd q0 = [this] {
    Eigen::VectorXd q = m.nominalConfiguration();
    q[2] = 0.86;
    return q;
  }();
};

/// Times `solve` (one plan per iteration); reports Ipopt's iterations and time per iteration.
/// One plan first, untimed: a process's first plan pays for its memory and code being touched
/// for the first time (the crab 141 ms against 94 for the next, with the same instructions:
/// docs/plan-decisions.md "The drive under 0.1 s"); the benchmark times the plans after it, as a
/// planner in a running harness makes them.
template <class Solve>
void timePlans(benchmark::State& state, Solve solve) {
  int iterations = 0, newton = 0, regularized = 0;
  double seconds = 0.0, evaluation = 0.0, linear = -1.0;
  if (!solve().report.success) state.SkipWithError("the untimed first plan did not converge");
  for (auto _ : state) {
    const plan::Plan p = solve();
    if (!p.report.success) state.SkipWithError(p.report.status.c_str());
    iterations = p.report.iterations;
    newton = p.report.newton_iterations;
    regularized = p.report.regularized_iterations;
    seconds = p.report.solve_time_s;
    evaluation = p.report.evaluation_time_s;
    linear = p.report.linear_solver_s;
  }
  if (linear >= 0.0 && seconds > 0.0) state.counters["linear_solver_share"] = linear / seconds;
  state.counters["ipopt_iterations"] = iterations;
  state.counters["newton_iterations"] = newton;  // of them, with the exact Hessian
  state.counters["regularized_iterations"] =
      regularized;  // of them, their Hessian regularized by Ipopt's inertia correction
  state.counters["ms_per_iteration"] = iterations > 0 ? 1e3 * seconds / iterations : 0.0;
  state.counters["evaluation_share"] =
      seconds > 0.0 ? evaluation / seconds : 0.0;  // the rest: Ipopt and its linear solver
}

// Arg: a Path.
void BM_PlanDriveCrab(benchmark::State& state) {
  const Setup s(static_cast<int>(state.range(0)));
  const plan::DriveGoal goal{s.q0[0] + 3.0, s.q0[1] + 2.0, 0.0};
  timePlans(state, [&] { return s.planner.drive(s.q0, goal); });
}
BENCHMARK(BM_PlanDriveCrab)
    ->Arg(kShipped)
    ->Arg(kNewtonFinish)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void BM_PlanStepTurn30(benchmark::State& state) {
  const Setup s(static_cast<int>(state.range(0)));
  plan::StepGoal goal;
  goal.turn = 30.0 * M_PI / 180.0;
  timePlans(state, [&] { return s.planner.step(s.q0, goal); });
}
BENCHMARK(BM_PlanStepTurn30)
    ->Arg(kShipped)
    ->Arg(kNewtonFinish)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// A family of solves timed together, one round per benchmark iteration: the time is the
/// family's total; counters give the iterations' median, least and most, the median solve time,
/// the family's time per iteration and the share in our own evaluations. One solve's iteration
/// count moves a lot with small changes to the problem (docs/plan-decisions.md), so speed work is
/// judged on a family's median. `solve(goal)` plans one; with `warm`, each must have used its warm
/// plan.
template <class Goal, class Solve>
void timeFamily(benchmark::State& state, const std::vector<Goal>& goals, Solve solve,
                bool warm = false) {
  std::vector<double> iterations, seconds, newton;
  double evaluation = 0.0, linear = 0.0;
  for (auto _ : state) {
    iterations.clear();
    seconds.clear();
    newton.clear();
    evaluation = 0.0;
    linear = 0.0;
    for (const Goal& goal : goals) {
      const plan::Plan p = solve(goal);
      if (!p.report.success) state.SkipWithError(p.report.status.c_str());
      if (warm && !p.warm_started) state.SkipWithError("the warm plan was not used");
      iterations.push_back(p.report.iterations);
      newton.push_back(p.report.newton_iterations);
      seconds.push_back(p.report.solve_time_s);
      evaluation += p.report.evaluation_time_s;
      linear += p.report.linear_solver_s;  // −1 per solve with MUMPS
    }
  }
  if (iterations.empty()) return;
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  state.counters["ipopt_iterations_median"] = median(iterations);
  state.counters["ipopt_iterations_min"] = *std::min_element(iterations.begin(), iterations.end());
  state.counters["ipopt_iterations_max"] = *std::max_element(iterations.begin(), iterations.end());
  state.counters["newton_iterations_median"] = median(newton);  // of them, with the exact Hessian
  state.counters["solve_s_median"] = median(seconds);
  double it = 0.0, sec = 0.0;
  for (size_t i = 0; i < iterations.size(); ++i) it += iterations[i], sec += seconds[i];
  state.counters["ms_per_iteration"] = it > 0.0 ? 1e3 * sec / it : 0.0;
  state.counters["evaluation_share"] =
      sec > 0.0 ? evaluation / sec : 0.0;  // the rest: Ipopt and its linear solver
  if (linear >= 0.0 && sec > 0.0) state.counters["linear_solver_share"] = linear / sec;
}

/// Nine crab drives around the benchmark's goal (3 m forward, 2 m left; ±0.25 m each way).
std::vector<plan::DriveGoal> driveFamily(const Setup& s) {
  std::vector<plan::DriveGoal> goals;
  for (double df : {-0.25, 0.0, 0.25})
    for (double dl : {-0.25, 0.0, 0.25})
      goals.push_back({s.q0[0] + 3.0 + df, s.q0[1] + 2.0 + dl, 0.0});
  return goals;
}

/// Step turns by these angles (degrees), the benchmark's gait.
std::vector<plan::StepGoal> stepTurns(std::initializer_list<double> degrees) {
  std::vector<plan::StepGoal> goals;
  for (double deg : degrees) {
    goals.emplace_back();
    goals.back().turn = deg * M_PI / 180.0;
  }
  return goals;
}

void BM_PlanDriveFamily(benchmark::State& state) {
  const Setup s(static_cast<int>(state.range(0)));
  timeFamily(state, driveFamily(s),
             [&](const plan::DriveGoal& g) { return s.planner.drive(s.q0, g); });
}
BENCHMARK(BM_PlanDriveFamily)
    ->Arg(kShipped)
    ->Arg(kNewtonFinish)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// The stepping counterpart of BM_PlanDriveFamily: five step turns around the benchmark's.
void BM_PlanStepTurnFamily(benchmark::State& state) {
  const Setup s(static_cast<int>(state.range(0)));
  timeFamily(state, stepTurns({20.0, 25.0, 30.0, 35.0, 40.0}),
             [&](const plan::StepGoal& g) { return s.planner.step(s.q0, g); });
}
BENCHMARK(BM_PlanStepTurnFamily)
    ->Arg(kShipped)
    ->Arg(kNewtonFinish)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// Replanning: the drive family, each warm-started from the plan of the benchmark's goal (solved
/// once, untimed; resampled onto each goal's duration and bent onto its goal). What a machine
/// that already has a plan pays when its goal moves by up to a third of a metre.
void BM_ReplanDriveFamilyWarm(benchmark::State& state) {
  const Setup s;
  const plan::Plan centre =
      s.planner.drive(s.q0, plan::DriveGoal{s.q0[0] + 3.0, s.q0[1] + 2.0, 0.0});
  timeFamily(
      state, driveFamily(s),
      [&](const plan::DriveGoal& g) { return s.planner.drive(s.q0, g, 0.01, &centre); }, true);
}
BENCHMARK(BM_ReplanDriveFamilyWarm)->Unit(benchmark::kMillisecond)->Iterations(1);

/// Replanning a step turn: BM_PlanStepTurnFamily's 20°, 25°, 35° and 40°, each warm-started
/// from the 30° plan (solved once, untimed; the same gait, so the same nodes, its base path bent
/// onto each goal).
void BM_ReplanStepTurnFamilyWarm(benchmark::State& state) {
  const Setup s;
  const plan::Plan centre = s.planner.step(s.q0, stepTurns({30.0}).front());
  timeFamily(
      state, stepTurns({20.0, 25.0, 35.0, 40.0}),
      [&](const plan::StepGoal& g) { return s.planner.step(s.q0, g, 0.01, &centre); }, true);
}
BENCHMARK(BM_ReplanStepTurnFamilyWarm)->Unit(benchmark::kMillisecond)->Iterations(1);

/// Ipopt on the local QP of the converged plan (nlp/local_qp.hpp; docs/plan-decisions.md "How fast
/// Ipopt can be here"): the same costs, variables and sparsity, the constraints linearized at the
/// plan, from the same straight-line guess. The plan is the QP's solution, so this is the floor
/// under BM_PlanDriveCrab / BM_PlanStepTurn30 for Ipopt and MUMPS on this transcription. The NLP is
/// solved once, untimed; `state.range(0)` 1: with Mehrotra's predictor-corrector.
template <class Goal>
void timeLocalQp(benchmark::State& state, const Setup& s, const Goal& goal, const plan::Plan& at) {
  nlp::IpoptOptions o = nlp::forQuadraticProblem(s.planner.config().ipoptFor(false));
  o.mehrotra = state.range(0) != 0;
  int iterations = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const plan::PlannerDiagnostics::LocalQpSolve qp =
        plan::PlannerDiagnostics(s.planner).localQp(s.q0, goal, at, o);
    if (!qp.report.success) state.SkipWithError(qp.report.status.c_str());
    iterations = qp.report.iterations;
    seconds = qp.report.solve_time_s;
  }
  state.counters["ipopt_iterations"] = iterations;
  state.counters["ms_per_iteration"] = iterations > 0 ? 1e3 * seconds / iterations : 0.0;
  state.counters["qp_solve_s"] =
      seconds;  // the solve alone; the problem's construction is outside it
}

void BM_IpoptOnDriveLocalQp(benchmark::State& state) {
  const Setup s;
  const plan::DriveGoal goal{s.q0[0] + 3.0, s.q0[1] + 2.0, 0.0};
  timeLocalQp(state, s, goal, s.planner.drive(s.q0, goal));
}
BENCHMARK(BM_IpoptOnDriveLocalQp)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_IpoptOnStepTurn30LocalQp(benchmark::State& state) {
  const Setup s;
  plan::StepGoal goal;
  goal.turn = 30.0 * M_PI / 180.0;
  timeLocalQp(state, s, goal, s.planner.step(s.q0, goal));
}
BENCHMARK(BM_IpoptOnStepTurn30LocalQp)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// One sample of the self-collision row at the nominal posture (the arm ~1.3 m from the body, as
/// in the drive and step plans): its value, and with `state.range(0)` its gradient too.
void BM_SelfCollisionSample(benchmark::State& state) {
  const model::Model m = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const plan::PlannerConfig cfg = plan::loadPlannerConfig(plan::defaultPlannerPath());
  const plan::CollisionCovers covers = plan::CollisionCovers::of(
      m, plan::CollisionPairs::heap(m, m.source()), cfg.limits.self_collision_sphere_cell_m);
  plan::PlanKinematics kin(m);
  const plan::Grid grid(2, 2.0, m.nu());
  const plan::SelfCollision row(grid, kin, covers.covers, covers.pairs,
                                cfg.limits.self_collision_min_distance_m,
                                cfg.limits.self_collision_softness_m);
  kin.setState(kin.planCoordinates(m.nominalConfiguration()));
  Eigen::RowVectorXd gradient(m.nu());
  for (auto _ : state)
    benchmark::DoNotOptimize(row.smoothDistance(state.range(0) ? &gradient : nullptr));
}
BENCHMARK(BM_SelfCollisionSample)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
