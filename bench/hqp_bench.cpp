// The hierarchical QP on a stack shaped like the whole-body controller's: 41 variables
// (29 accelerations + 12 contact forces), 5 levels, 30 inequality rows (24 at the top: friction
// pyramids, normal-force minimum, limits; 2 in each of levels 3 and 4), equality rows
// 6 / 9 / 12 / 6 / 41. Data vary slowly between calls as they do tick to tick; 64 precomputed
// variants are cycled. Cold: no warm start; warm: each level starts from its last active set.
#include <limits>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "walkex/control/hqp/hierarchical_qp.hpp"

namespace walkex::control {
namespace {

struct Level {
  Eigen::MatrixXd A, D;
  Eigen::VectorXd b, lo, hi;
};

struct Stack {
  std::vector<Level> levels;
};

std::vector<Stack> makeStacks(int count) {
  constexpr int n = 41;
  std::mt19937 rng(42);
  std::normal_distribution<double> N(0.0, 1.0);
  const auto rnd = [&](int r, int c) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return N(rng); }));
  };
  const int me[5] = {6, 9, 12, 6, n}, mi[5] = {24, 0, 2, 2, 0};
  Stack base;
  const Eigen::VectorXd xf = rnd(n, 1);
  for (int k = 0; k < 5; ++k) {
    Level L;
    L.A = k == 4 ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n)) : rnd(me[k], n);
    L.b = k == 0   ? Eigen::VectorXd(L.A * xf)
          : k == 4 ? Eigen::VectorXd::Zero(n)
                   : Eigen::VectorXd(3.0 * rnd(me[k], 1));
    L.D = rnd(mi[k], n);
    // Bounds placed so that about a third of the rows end up active.
    L.hi = L.D * xf + 0.3 * rnd(mi[k], 1).cwiseAbs();
    L.lo = Eigen::VectorXd::Constant(mi[k], -std::numeric_limits<double>::infinity());
    base.levels.push_back(L);
  }
  std::vector<Stack> stacks(count, base);
  for (int s = 1; s < count; ++s) {  // a slow drift, as between controller ticks
    stacks[s] = stacks[s - 1];
    for (auto& L : stacks[s].levels) {
      L.b += 1e-3 * rnd(static_cast<int>(L.b.size()), 1);
      L.hi += 1e-3 * rnd(static_cast<int>(L.hi.size()), 1);
    }
  }
  return stacks;
}

void runStack(benchmark::State& state, bool warm) {
  static const std::vector<Stack> stacks = makeStacks(64);
  HqpOptions options;
  options.warm_start = warm;
  HierarchicalQp hqp(41, 5, 80, 40, options);
  size_t i = 0;
  double levels_us[5] = {0, 0, 0, 0, 0};
  int iterations = 0;
  for (auto _ : state) {
    const Stack& s = stacks[i++ % stacks.size()];
    hqp.reset();
    for (const Level& L : s.levels) {
      hqp.beginLevel();
      hqp.addEquality(L.A, L.b);
      if (L.D.rows()) hqp.addInequality(L.D, L.lo, L.hi);
    }
    if (!hqp.solve()) state.SkipWithError("a level failed");
    for (int k = 0; k < 5; ++k) {
      levels_us[k] += hqp.level(k).time_us;
      iterations += hqp.level(k).qp_iterations;
    }
    benchmark::DoNotOptimize(hqp.x().data());
  }
  const double runs = static_cast<double>(state.iterations());
  for (int k = 0; k < 5; ++k)
    state.counters["level" + std::to_string(k + 1) + "_us"] = levels_us[k] / runs;
  state.counters["qp_iterations"] = iterations / runs;
}

void BM_HqpWbcShapedStack_Cold(benchmark::State& state) { runStack(state, false); }
void BM_HqpWbcShapedStack_Warm(benchmark::State& state) { runStack(state, true); }
BENCHMARK(BM_HqpWbcShapedStack_Cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HqpWbcShapedStack_Warm)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace walkex::control
