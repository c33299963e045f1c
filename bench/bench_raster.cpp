// Google Benchmark of the rasterizer on the makie bowl (≈50k triangles, unculled, 1024² residual texture,
// 256² sphere map), as `urushi render` draws it. The comparison with llvmpipe in the same run is
// tools/llvmpipe/bench_llvmpipe.cpp; this one tracks urushi alone, per filter, size and thread count.
//   bench_raster --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "core/render/makie_pass.h"

namespace urushi {
namespace {

// One timed frame, out of line so that a profiler can count it alone:
//   valgrind --tool=callgrind --toggle-collect='*timed_frame*' bench_raster --benchmark_filter=...
[[gnu::noinline]] void timed_frame(Rasterizer& rasterizer, const MakiePass& scene, Framebuffer& framebuffer) {
  draw_makie_pass(rasterizer, scene, framebuffer);
}

void BM_MakieBowl(benchmark::State& state) {
  MakiePassOptions options;
  options.width = static_cast<int>(state.range(0));
  options.height = options.width * 9 / 16;
  options.filter = static_cast<Filter>(state.range(1));
  MakiePass scene;
  if (!prepare_makie_pass(options, scene)) {
    state.SkipWithError("cannot prepare the bowl scene");
    return;
  }
  ThreadPool pool(static_cast<unsigned>(state.range(2)));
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

BENCHMARK(BM_MakieBowl)
    ->ArgNames({"width", "filter", "threads"})
    ->ArgsProduct({{1280, 1920}, {0, 1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
