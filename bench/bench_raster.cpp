// Google Benchmark of the rasterizer on the makie bowl (≈50k triangles, unculled, 1024² residual texture,
// 256² sphere map), as `urushi render` draws it. The comparison with llvmpipe in the same run is
// tools/llvmpipe/bench_llvmpipe.cpp; this one tracks urushi alone, per filter, size and thread count, and per
// instruction set of the dispatched kernels.
//   bench_raster --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "core/base/simd_targets.h"
#include "core/render/makie_pass.h"

namespace urushi {
namespace {

// One timed frame, out of line so that a profiler can count it alone:
//   valgrind --tool=callgrind --toggle-collect='*timed_frame*' bench_raster --benchmark_filter=...
[[gnu::noinline]] void timed_frame(Rasterizer& rasterizer, const MakiePass& scene, Framebuffer& framebuffer) {
  draw_makie_pass(rasterizer, scene, framebuffer);
}

void run_bowl(benchmark::State& state, int width, Filter filter, unsigned threads) {
  MakiePassOptions options;
  options.width = width;
  options.height = options.width * 9 / 16;
  options.filter = filter;
  MakiePass scene;
  if (!prepare_makie_pass(options, scene)) {
    state.SkipWithError("cannot prepare the bowl scene");
    return;
  }
  ThreadPool pool(threads);
  Rasterizer rasterizer(pool);
  Framebuffer framebuffer(scene.width, scene.height);
  // The first frame grows the rasterizer's buffers to their working size; every later one reuses them.
  draw_makie_pass(rasterizer, scene, framebuffer);
  for (auto _ : state) {
    timed_frame(rasterizer, scene, framebuffer);
    benchmark::DoNotOptimize(framebuffer.colour8_row(0));
  }
  state.counters["fragments"] = static_cast<double>(rasterizer.last_draw().fragments_shaded);
}

void BM_MakieBowl(benchmark::State& state) {
  run_bowl(state, static_cast<int>(state.range(0)), static_cast<Filter>(state.range(1)),
           static_cast<unsigned>(state.range(2)));
}

BENCHMARK(BM_MakieBowl)
    ->ArgNames({"width", "filter", "threads"})
    ->ArgsProduct({{1280, 1920}, {0, 1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The bowl at 1280×720, trilinear, on one thread, with the kernels dispatched to one instruction set: `target`
// indexes core/base/simd_targets.h's available_targets() (the baseline first, the best last), so one run
// compares the targets this processor supports, alternated with --benchmark_repetitions.
void BM_MakieBowlByTarget(benchmark::State& state) {
  const std::vector<std::int64_t> targets = simd::available_targets();
  const auto k = static_cast<std::size_t>(state.range(0));
  if (k >= targets.size()) {
    state.SkipWithError("no such target on this processor");
    return;
  }
  simd::force_target(targets[k]);
  state.SetLabel(simd::target_name(targets[k]));
  run_bowl(state, 1280, Filter::kLinearMipmapLinear, 1);
  simd::force_target(0);
}

BENCHMARK(BM_MakieBowlByTarget)->ArgNames({"target"})->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->UseRealTime();

// The bowl at 1280×720, trilinear, on `threads`, at `samples`, through the stencil test (docs/fixed_function.md §21):
// `stencil` 0 off, 1 tested and not written (EQUAL 0 on a stencil cleared to 0: every fragment passes, as the
// reflected pieces of a mirror pass where the mirror is), 2 tested and written (ALWAYS, REPLACE: a marking pass
// with colour on). The same picture in all three, so the difference is the stencil loop's cost.
void BM_MakieBowlStencil(benchmark::State& state) {
  MakiePassOptions options;
  options.width = 1280;
  options.height = 720;
  options.samples = static_cast<int>(state.range(1));
  MakiePass scene;
  if (!prepare_makie_pass(options, scene)) {
    state.SkipWithError("cannot prepare the bowl scene");
    return;
  }
  const int mode = static_cast<int>(state.range(0));
  scene.state.stencil.enabled = mode > 0;
  scene.state.stencil.func = mode == 1 ? StencilFunc::kEqual : StencilFunc::kAlways;
  scene.state.stencil.ref = mode == 1 ? 0 : 1;
  scene.state.stencil.pass = mode == 1 ? StencilOp::kKeep : StencilOp::kReplace;
  ThreadPool pool(static_cast<unsigned>(state.range(2)));
  Rasterizer rasterizer(pool);
  Framebuffer framebuffer = make_target(scene);
  const Rasterizer::ClearValues clear{scene.background, 1.0f, 0};
  rasterizer.draw(scene.mesh, scene.state, framebuffer, &clear);
  for (auto _ : state) {
    rasterizer.draw(scene.mesh, scene.state, framebuffer, &clear);
    benchmark::DoNotOptimize(framebuffer.samples() > 1 ? framebuffer.sample_plane(0).colour8_row(0)
                                                       : framebuffer.colour8_row(0));
  }
}

BENCHMARK(BM_MakieBowlStencil)
    ->ArgNames({"stencil", "samples", "threads"})
    ->ArgsProduct({{0, 1, 2}, {1, 4}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
