// Google Benchmark of sphere-map generation (paper §3.2–3.3): the per-pixel reference against the fast
// re-calculation, for 1, 3 and 10 lights spread over the sphere (urushi spheremap --spread N) at 256² and 512²,
// 2 threads, with gold-metallic-paint as its analytic Lafortune fit (table:0) and as the paper's specular-frame
// table of it (table:1, 490 entries, as `urushi brdf tabulate --budget 500` makes it): the reference evaluates the
// BRDF at every pixel, the fast path only at the mesh's vertices, either with one disc mesh shared by all lights
// and a lobe mesh per light (shared:1, the default from two lights on) or with one whole mesh per light (shared:0). The
// fast path's error against the reference of the same BRDF is a counter of the same run.
//   bench_spheremap --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "core/brdf/presets.h"
#include "core/brdf/specular_frame_table.h"
#include "core/spheremap/fast_spheremap.h"
#include "core/spheremap/reference.h"

namespace urushi {
namespace {

void BM_SphereMap(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0)), lights_count = static_cast<int>(state.range(1));
  const bool fast = state.range(2) != 0, table = state.range(3) != 0, shared = state.range(4) != 0;
  static const BrdfPtr analytic = *make_preset("gold-metallic-paint");
  static const BrdfPtr tabulated = std::make_shared<SpecularFrameTable>(*tabulate(*analytic, 500));
  const BrdfPtr brdf = table ? tabulated : analytic;
  const auto lights = spread_lights(lights_count);
  ThreadPool pool(2);
  SphereMapMeshOptions options;
  options.path = shared ? SphereMapMeshOptions::Path::kShared : SphereMapMeshOptions::Path::kPerLight;
  FastSphereMap fast_map(pool, options);
  Framebuffer target(size, size, Framebuffer::Format::kRgbaF);
  ImageRgbaF map;
  for (auto _ : state) {
    if (fast) {
      fast_map.render(*brdf, lights, target);
      benchmark::DoNotOptimize(target.colourf_row(0));
    } else {
      map = render_reference_sphere_map(*brdf, lights, size, pool);
      benchmark::DoNotOptimize(map.data());
    }
  }
  if (fast) {
    const SphereMapError e =
        compare_sphere_maps(render_reference_sphere_map(*brdf, lights, size, pool), FastSphereMap::image(target));
    state.counters["rms_of_peak"] = e.rms;
    state.counters["max_in_highlight"] = e.max_in_highlight;
  }
}

BENCHMARK(BM_SphereMap)
    ->ArgNames({"size", "lights", "fast", "table", "shared"})
    ->ArgsProduct({{256, 512}, {1, 3, 10}, {0}, {0, 1}, {0}})
    ->ArgsProduct({{256, 512}, {1, 3, 10}, {1}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
