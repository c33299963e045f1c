// The makie decomposition of §4.2 (Eq. 3–4 and the residual) on a 24-megapixel photo (6000×4000) held in
// memory, into a reused output and in place, at 1 and 2 threads; and the 8-bit texture encoding separately.
// The speed goal is ≤ 0.3 s for the decomposition on 2 cores. Run with --benchmark_repetitions=5 for the
// median.
#include <benchmark/benchmark.h>

#include "core/base/thread_pool.h"
#include "core/makie/basis.h"
#include "core/makie/decompose.h"
#include "core/makie/texture.h"

namespace urushi {
namespace {

constexpr int kWidth = 6000, kHeight = 4000;

const glm::vec3 kRed{0.42f, 0.05f, 0.02f}, kGreen{0.04f, 0.22f, 0.03f}, kWhite{0.55f, 0.53f, 0.48f};
const glm::vec3 kGold{0.85f, 0.62f, 0.22f};

// A cheap stand-in photo: varying p and patches, so no branch or value is constant.
const ImageRgbaF& photo() {
  static const ImageRgbaF image = [] {
    ImageRgbaF p(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const float metal = static_cast<float>((x * 7 + y * 3) % 101) / 100.0f;
        const glm::vec3 c = (x / 500 + y / 500) % 3 == 0 ? kRed : (x / 500 + y / 500) % 3 == 1 ? kGreen : kWhite;
        const glm::vec3 t = metal * kGold + (1.0f - metal) * c;
        p.at(x, y) = {t.x, t.y, t.z, 1.0f};
      }
    return p;
  }();
  return image;
}

const MakieBasis& basis() {
  static const MakieBasis b = *make_makie_basis({{kRed, kGreen, kWhite}, kGold});
  return b;
}

void BM_Decompose24MP(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  ImageRgbaF out;
  decompose_makie(photo(), basis(), out, pool);  // touches the output's pages once
  for (auto _ : state) {
    decompose_makie(photo(), basis(), out, pool);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kWidth * kHeight);
}
BENCHMARK(BM_Decompose24MP)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// In place, as `urushi makie` runs it: half the memory traffic. Each pass decomposes the previous output,
// which costs the same arithmetic (every texel still runs Eq. 3–4 and the residual).
void BM_DecomposeInPlace24MP(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  ImageRgbaF image = photo();
  for (auto _ : state) {
    decompose_makie(image, basis(), image, pool);
    benchmark::DoNotOptimize(image.data());
  }
  state.SetItemsProcessed(state.iterations() * kWidth * kHeight);
}
BENCHMARK(BM_DecomposeInPlace24MP)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodeTexture24MP(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  const ImageRgbaF d = decompose_makie(photo(), basis(), pool);
  for (auto _ : state) {
    ImageRgba8 texture = makie_texture(d, glm::vec3(1.0f), pool);
    benchmark::DoNotOptimize(texture.data());
  }
  state.SetItemsProcessed(state.iterations() * kWidth * kHeight);
}
BENCHMARK(BM_EncodeTexture24MP)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
