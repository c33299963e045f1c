// Google Benchmark of core/nashiji's ray–flake tests: nanoseconds per test, the exact superellipsoid against
// the zero-thickness platelet, for rays that hit the flake and rays that pass through its bounding box but
// miss it (the rays a flake's BVH leaf hands over), for sharp flakes (e1 = e2 = 0.1) and round ones (e1 = e2
// = 1), c/a = 0.02. Rays come at most 50° from the flake's normal, as through a coat (refraction into urushi
// keeps them within 42° of the surface), from ~3a away, 1024 of each kind, fixed seed. superellipsoid_gauge
// is one evaluation of N with its gradient's powers: the exact test's unit of work. Timings on shared
// machines are noisy: interleave the runs and read the medians,
//   bench_nashiji --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
//                 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/nashiji/superellipsoid.h"

namespace urushi {
namespace {

constexpr int kRays = 1024;

Superellipsoid bench_flake(float e) {
  Superellipsoid flake;
  flake.half_axes = {1e-4f, 0.8e-4f, 2e-6f};
  flake.shape = {e, e};
  return flake;
}

bool in_box(const Superellipsoid& flake, const Ray& ray) {
  float t0 = ray.t_min, t1 = ray.t_max;
  for (int i = 0; i < 3; ++i) {
    const float inv = 1.0f / ray.direction[i];
    float near = (-flake.half_axes[i] - ray.origin[i]) * inv, far = (flake.half_axes[i] - ray.origin[i]) * inv;
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
  }
  return t0 <= t1;
}

// Rays at most 50° from the normal through random points of the box widened by a quarter, kept if they are
// of the wanted kind: hitting the exact flake, or meeting its box and missing it.
std::vector<Ray> bench_rays(const Superellipsoid& flake, bool hitting) {
  std::mt19937 rng(hitting ? 17 : 29);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<Ray> rays;
  const glm::vec3 h = flake.half_axes;
  while (rays.size() < kRays) {
    const float cos_theta = 1.0f - unit(rng) * (1.0f - std::cos(0.8727f)), phi = 6.2831853f * unit(rng);
    const float sin_theta = std::sqrt(1.0f - cos_theta * cos_theta);
    const glm::vec3 direction(sin_theta * std::cos(phi), sin_theta * std::sin(phi),
                              unit(rng) < 0.5f ? cos_theta : -cos_theta);
    const glm::vec3 target = 1.25f * (2.0f * glm::vec3(unit(rng), unit(rng), unit(rng)) - 1.0f) * h;
    Ray ray;
    ray.origin = target - 3.0f * h.x * direction;
    ray.direction = direction;
    FlakeHit hit;
    if (intersect_superellipsoid(flake, ray, hit) == hitting && (hitting || in_box(flake, ray))) {
      rays.push_back(ray);
    }
  }
  return rays;
}

template <bool (*kTest)(const Superellipsoid&, const Ray&, FlakeHit&)>
void BM_Flake(benchmark::State& state) {
  const Superellipsoid flake = bench_flake(state.range(0) == 0 ? 0.1f : 1.0f);
  const std::vector<Ray> rays = bench_rays(flake, state.range(1) != 0);
  std::size_t hits = 0;
  for (auto _ : state) {
    hits = 0;
    float sum = 0.0f;
    for (const Ray& ray : rays) {
      FlakeHit hit;
      if (kTest(flake, ray, hit)) {
        ++hits;
        sum += hit.t + hit.normal.z;
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["hit%"] = 100.0 * static_cast<double>(hits) / kRays;
  state.counters["ns/ray"] = benchmark::Counter(
      static_cast<double>(kRays), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Gauge(benchmark::State& state) {
  const Superellipsoid flake = bench_flake(state.range(0) == 0 ? 0.1f : 1.0f);
  std::vector<glm::vec3> points;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (int i = 0; i < kRays; ++i) points.push_back(glm::vec3(unit(rng), unit(rng), unit(rng)) * flake.half_axes);
  for (auto _ : state) {
    float sum = 0.0f;
    for (const glm::vec3& p : points) sum += superellipsoid_gauge(flake, p);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns/point"] = benchmark::Counter(
      static_cast<double>(kRays), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Args: {exponent (0: e = 0.1, 1: e = 1), rays (1: hitting, 0: missing in the box)}.
BENCHMARK(BM_Flake<intersect_superellipsoid>)->ArgNames({"e1", "hit"})->ArgsProduct({{0, 1}, {1, 0}});
BENCHMARK(BM_Flake<intersect_platelet>)->ArgNames({"e1", "hit"})->ArgsProduct({{0, 1}, {1, 0}});
BENCHMARK(BM_Gauge)->ArgName("e1")->Arg(0)->Arg(1);

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
