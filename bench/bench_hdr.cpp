// core/hdr against the goal: calibrate + merge of nine 640×480 shots faster than OpenCV's CalibrateDebevec +
// MergeDebevec (≈ 0.43 s on this machine). The bracket is tests/hdr's scene shot in memory by tools/synth's camera,
// so file decoding is not measured (nor is it in the OpenCV figure). Argument: threads.
//   bench_hdr --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "core/hdr/calibrate.h"
#include "core/hdr/merge.h"
#include "tests/hdr/synthetic_bracket.h"

namespace urushi {
namespace {

const Bracket& bracket() {
  static const Bracket b =
      synthetic::shoot(synthetic::lacquer_scene(640, 480), synthetic::CameraModel{}, synthetic::stops(9), 2024);
  return b;
}

void BM_Calibrate(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  for (auto _ : state) {
    auto cal = calibrate_response(bracket(), {}, pool);
    benchmark::DoNotOptimize(cal);
  }
}

void BM_Merge(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  const CameraResponse response = calibrate_response(bracket(), {}, pool).value().response;
  for (auto _ : state) {
    auto merged = merge_bracket(bracket(), response, pool);
    benchmark::DoNotOptimize(merged);
  }
}

void BM_CalibrateAndMerge(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  for (auto _ : state) {
    auto cal = calibrate_response(bracket(), {}, pool);
    auto merged = merge_bracket(bracket(), cal.value().response, pool);
    benchmark::DoNotOptimize(merged);
  }
}

BENCHMARK(BM_Calibrate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Merge)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CalibrateAndMerge)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
