// One 800×600 frame of drive_over_bump's terrain and machine, offscreen on OSMesa (llvmpipe), per
// view; and its PNG encoding. The [report] issue's goal: ≤ 100 ms a frame on one core.
#include <benchmark/benchmark.h>

#include "walkex/model/load.hpp"
#include "walkex/render/renderer.hpp"
#include "walkex/terrain/generate.hpp"

namespace walkex::render {
namespace {

struct Rig {
  model::Model model = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  terrain::Terrain terrain =
      terrain::generate(terrain::loadTerrainSpec(model::assetPath("terrain/bump_firm.yaml")), 1);
  Renderer renderer{model, terrain, loadVisuals(model, model::defaultUrdfPath()), 800, 600};
  FrameState frame;
  Rig() {
    frame.q = model.nominalConfiguration();
    frame.q[0] = 4.0;
    for (double x = 0.0; x <= 8.0; x += 0.05) frame.reference_path.emplace_back(x, 0.0, 1.0);
    frame.executed_path = frame.reference_path;
  }
};

Rig& rig() {
  static Rig r;
  return r;
}

void BM_RenderFrame(benchmark::State& state) {
  Rig& r = rig();
  const View view = static_cast<View>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(r.renderer.render(r.frame, view));
  state.SetLabel(viewName(view));
}
BENCHMARK(BM_RenderFrame)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_WritePng(benchmark::State& state) {
  Rig& r = rig();
  const Image img = r.renderer.render(r.frame, View::kChase);
  const std::string path = "/tmp/walkex_bench_frame.png";
  for (auto _ : state) writePng(img, path);
}
BENCHMARK(BM_WritePng)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace walkex::render
