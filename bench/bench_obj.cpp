// Loading a 1M-triangle OBJ (≈100 MB): the OBJ loader's speed, reported as a median over repetitions.
//   bench_obj --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/geometry/obj.h"
#include "core/geometry/shapes.h"

namespace urushi {
namespace {

void BM_LoadObj(benchmark::State& state) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "urushi-bench-million.obj";
  if (!write_obj(path, make_bowl(BowlShape::with_triangle_budget(1'000'000))).ok()) {
    state.SkipWithError("cannot write the OBJ");
    return;
  }
  for (auto _ : state) {
    Result<Mesh> mesh = load_obj(path);
    if (!mesh.ok()) state.SkipWithError(mesh.error().message.c_str());
    benchmark::DoNotOptimize(mesh);
  }
  std::filesystem::remove(path);
}

BENCHMARK(BM_LoadObj)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
