// Frame conversions of platform/capture (issue 6): YUYV, NV12 and MJPEG → RGBA8 at 1920×1080 and 4056×3040
// (a 12 MP Raspberry Pi HQ sensor), one thread. items_per_second is frames per second.
#include <benchmark/benchmark.h>

#include <cmath>

#include "platform/capture/convert.h"

namespace urushi::capture {
namespace {

// A smooth picture with some detail, so MJPEG sizes are realistic (not a flat field).
ImageRgba8 test_picture(int w, int h) {
  ImageRgba8 image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      image.at(x, y) = {std::uint8_t(x * 255 / w), std::uint8_t(y * 255 / h),
                        std::uint8_t(128 + 100 * std::sin(x * 0.05) * std::cos(y * 0.03)), 255};
  return image;
}

void BM_Yuyv(benchmark::State& state) {
  const int w = int(state.range(0)), h = int(state.range(1));
  const auto yuyv = rgba_to_yuyv(test_picture(w, h), {});
  ImageRgba8 out(w, h);
  for (auto _ : state) {
    yuyv_to_rgba(yuyv.data(), std::size_t(w) * 2, {}, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Nv12(benchmark::State& state) {
  const int w = int(state.range(0)), h = int(state.range(1));
  const auto nv12 = rgba_to_nv12(test_picture(w, h), {});
  ImageRgba8 out(w, h);
  for (auto _ : state) {
    nv12_to_rgba(nv12.data(), std::size_t(w), nv12.data() + std::size_t(w) * h, std::size_t(w), {}, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Mjpeg(benchmark::State& state) {
  const int w = int(state.range(0)), h = int(state.range(1));
  const auto jpeg = rgba_to_mjpeg(test_picture(w, h), 90).value();
  ImageRgba8 out(w, h);
  for (auto _ : state) {
    if (!mjpeg_to_rgba(jpeg, out).ok()) state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_Yuyv)->Args({1920, 1080})->Args({4056, 3040})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Nv12)->Args({1920, 1080})->Args({4056, 3040})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mjpeg)->Args({1920, 1080})->Args({4056, 3040})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace urushi::capture

BENCHMARK_MAIN();
