// The hierarchical QP on a stack shaped like the whole-body controller's
// (tests/support/wbc_shaped_stack.hpp). Data vary slowly between calls as they do tick to tick;
// 64 precomputed variants are cycled. Cold: no warm start; warm: each level starts from its last
// active set.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "walkex/control/hqp/hierarchical_qp.hpp"
#include "wbc_shaped_stack.hpp"

namespace walkex::control {
namespace {

using Level = walkex::testing::StackLevel;

struct Stack {
  std::vector<Level> levels;
};

std::vector<Stack> makeStacks(int count) {
  std::mt19937 rng(42);
  std::normal_distribution<double> N(0.0, 1.0);
  const auto rnd = [&](int r, int c) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return N(rng); }));
  };
  const Stack base{walkex::testing::makeWbcShapedStack(rng, N)};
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
