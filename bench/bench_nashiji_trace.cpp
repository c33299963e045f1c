// Google Benchmark of the nashiji tracer against Embree 3 on the project's own flakes (issue 8: ≥ 30 stereo
// pairs per second at 640×480, 1 spp, 1e5 flakes on 2 cores; Embree's discs reach ~13 pairs/s on a comparable
// plate, and the project's tracer must beat Embree in the same run).
//
//  BM_TracerPair        NashijiTracer::render of the built-in lid, both eyes (stereo_views as `urushi nashiji
//                       --stereo` makes them), 640×480, 1 spp: the whole frame — refraction, flakes, shadow
//                       rays between flakes, absorption, shading.
//  BM_TracerPairSized   the same with 1e5 flakes on 2 threads at 640×480 and 1280×720 an eye, 1 and 16 spp.
//  BM_FieldPair         the same refracted rays, closest hit only, in the project's FlakeField (no shading):
//                       the index's share of the frame, and what Embree is compared with ray for ray.
//  BM_EmbreePair        the same rays in Embree 3, the flakes as RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT (centre,
//                       radius max(a, b), the flake's normal), rtcIntersect1 from the top surface to the
//                       ground, closest hit only.
//  BM_FieldBuild, BM_EmbreeBuild   the index over 1e4, 1e5, 1e6 flakes: time and bytes.
// Each on 1 and 2 threads, with the built-in density ("flakes" = 0: ~27k) and scaled to ~1e5 flakes. The
// refracted rays are computed per pixel as the tracer does — camera ray → the coat's top plane → refracted
// with the varnish's n — inside the pixel loop for all three, so that each pays the same camera cost.
// Timings on shared machines are noisy: interleave the runs and read the medians,
//   bench_nashiji_trace --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
//                       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <memory>

#include "core/nashiji/builtin_nashiji.h"
#include "core/nashiji/distribution.h"
#include "core/nashiji/flake_field.h"
#include "core/nashiji/nashiji_tracer.h"
#include "core/nashiji/stereo.h"
#include "core/raytrace/camera.h"
#include "core/raytrace/tiles.h"

#if defined(URUSHI_HAVE_EMBREE)
#include <embree3/rtcore.h>

#include <atomic>
#endif

namespace urushi {
namespace {

constexpr int kWidth = 640, kHeight = 480;
constexpr std::size_t kBuiltin = 0, kHundredThousand = 100'000;

// The built-in lid with its flakes (layers' density scaled so that there are about `target` flakes; 0 keeps the
// built-in density), made once per target.
struct Lid {
  NashijiScene scene;
  std::vector<Flake> flakes;
  std::unique_ptr<NashijiTracer> tracer;
  EyeView eyes[2];
};

const Lid& lid(std::size_t target) {
  static std::map<std::size_t, std::unique_ptr<Lid>> cache;
  auto& slot = cache[target];
  if (slot) return *slot;
  slot = std::make_unique<Lid>();
  Lid& l = *slot;
  l.scene = builtin_nashiji_scene();
  ThreadPool pool(2);
  auto generate = [&] {
    auto flakes = flakes_of_rectangle(l.scene.panel.coat, l.scene.panel.size_m, kDefaultFlakeBudget, &pool);
    if (!flakes) {
      std::fprintf(stderr, "%s\n", flakes.error().message.c_str());
      std::exit(1);
    }
    return std::move(flakes->flakes);
  };
  l.flakes = generate();
  if (target > 0) {
    const double scale = static_cast<double>(target) / static_cast<double>(l.flakes.size());
    for (NashijiLayer& layer : l.scene.panel.coat.layers) layer.density_per_m2 *= scale;
    l.flakes = generate();
  }
  auto tracer = NashijiTracer::make_with_flakes(l.scene.panel, l.flakes, l.scene.lights, NashijiOptions{});
  if (!tracer) {
    std::fprintf(stderr, "%s\n", tracer.error().message.c_str());
    std::exit(1);
  }
  l.tracer = std::move(*tracer);
  // The camera of `urushi nashiji --stereo pair` at its home pose.
  const glm::mat4 view = nashiji_view(l.scene, 0.0f, l.scene.pitch_deg, l.scene.distance);
  StereoRig rig;
  rig.convergence_m = l.scene.distance;
  const auto [left, right] =
      stereo_views(view, l.scene.fov_deg, float(kWidth) / kHeight, std::max(0.005f, l.scene.distance * 0.2f),
                   l.scene.distance * 4.0f + 1.0f, rig);
  l.eyes[0] = left;
  l.eyes[1] = right;
  return l;
}

// A pixel's ray inside the coat, as NashijiTracer::shade makes it: slab frame, from the top surface's point
// `origin` along the refracted `direction` (unit) for `length` down to the ground. False where the pixel misses
// the panel.
struct CoatRay {
  glm::vec3 origin, direction;
  float length;
};
struct CoatRays {
  glm::mat4 room_to_slab;
  float top, ior;
  glm::vec2 size;
  explicit CoatRays(const Lid& l)
      : room_to_slab(glm::inverse(l.scene.panel.placement)),
        top(static_cast<float>(coat_thickness_m(l.scene.panel.coat))),
        ior(static_cast<float>(l.scene.panel.coat.varnish.index_of_refraction)),
        size(l.scene.panel.size_m) {}
  bool operator()(const Ray& room, CoatRay& out) const {
    const glm::vec3 o = glm::vec3(room_to_slab * glm::vec4(room.origin, 1.0f));
    const glm::vec3 d = glm::normalize(glm::mat3(room_to_slab) * room.direction);
    if (!(d.z < 0.0f) || o.z < top) return false;
    const glm::vec3 p = o + ((top - o.z) / d.z) * d;
    if (p.x < 0.0f || p.y < 0.0f || p.x > size.x || p.y > size.y) return false;
    out.origin = p;
    out.direction = glm::refract(d, glm::vec3(0.0f, 0.0f, 1.0f), 1.0f / ior);
    out.length = top / -out.direction.z;
    return true;
  }
};

std::vector<FlakeShape> shapes_of(const Lid& l) {
  std::vector<FlakeShape> shapes;
  for (const NashijiLayer& layer : l.scene.panel.coat.layers) shapes.push_back(layer.shape);
  return shapes;
}

struct PairCount {
  std::size_t coat = 0, hits = 0;  // rays into the coat (pixels on the lid), and those meeting a flake
};

void counters(benchmark::State& state, const Lid& l, PairCount count) {
  state.counters["flakes"] = static_cast<double>(l.flakes.size());
  state.counters["coat rays"] = static_cast<double>(count.coat);
  state.counters["hits"] = static_cast<double>(count.hits);
  state.counters["pairs/s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["rays/s"] = benchmark::Counter(2.0 * kWidth * kHeight, benchmark::Counter::kIsIterationInvariantRate);
}

// A render of both eyes, `pixel_hit` giving each pixel centre's room ray the hit's t (> 0), 0 for a ray into the
// coat that meets no flake, and −1 off the lid.
template <class PixelHit>
PairCount render_pair(ThreadPool& pool, const Lid& l, PixelHit pixel_hit) {
  PairCount count;
  for (const EyeView& eye : l.eyes) {
    const RayCamera camera(eye.view, eye.projection, kWidth, kHeight);
    const ImageRgbaF image =
        render_tiles(pool, kWidth, kHeight, 1, [&](int, int, std::span<const glm::vec2> s, unsigned) {
          const float t = pixel_hit(camera.primary(s[0].x, s[0].y));
          return RgbaF{t, 0.0f, 0.0f, t > 0.0f ? 1.0f : 0.0f};
        });
    for (const RgbaF& p : image.pixels()) {
      count.coat += p.r >= 0.0f;
      count.hits += p.a > 0.0f;
    }
  }
  return count;
}

void BM_TracerPair(benchmark::State& state) {
  const Lid& l = lid(static_cast<std::size_t>(state.range(0)));
  ThreadPool pool(static_cast<unsigned>(state.range(1)));
  for (auto _ : state) {
    for (const EyeView& eye : l.eyes) {
      ImageRgbaF frame = l.tracer->render(eye.view, eye.projection, kWidth, kHeight, pool);
      benchmark::DoNotOptimize(frame.pixels().data());
    }
  }
  counters(state, l, {});
  state.counters["bytes"] = static_cast<double>(l.tracer->memory_bytes());
}

// The renderer at other sizes and sample counts (1e5 flakes, 2 threads): 640×480 and 1280×720 an eye, 1 sample a
// pixel and 16 (converged), the eyes as BM_TracerPair's for the picture's aspect. "rays/s" counts camera rays.
void BM_TracerPairSized(benchmark::State& state) {
  const Lid& l = lid(kHundredThousand);
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  const int spp = static_cast<int>(state.range(2));
  ThreadPool pool(2);
  const glm::mat4 view = nashiji_view(l.scene, 0.0f, l.scene.pitch_deg, l.scene.distance);
  StereoRig rig;
  rig.convergence_m = l.scene.distance;
  const auto [left, right] =
      stereo_views(view, l.scene.fov_deg, float(width) / float(height), std::max(0.005f, l.scene.distance * 0.2f),
                   l.scene.distance * 4.0f + 1.0f, rig);
  NashijiOptions options;
  options.spp = spp;
  auto tracer = NashijiTracer::make_with_flakes(l.scene.panel, l.flakes, l.scene.lights, options);
  if (!tracer) {
    state.SkipWithError(tracer.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    for (const EyeView& eye : {left, right}) {
      ImageRgbaF frame = (*tracer)->render(eye.view, eye.projection, width, height, pool);
      benchmark::DoNotOptimize(frame.pixels().data());
    }
  }
  state.counters["pairs/s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["rays/s"] =
      benchmark::Counter(2.0 * width * height * spp, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_FieldPair(benchmark::State& state) {
  const Lid& l = lid(static_cast<std::size_t>(state.range(0)));
  ThreadPool pool(static_cast<unsigned>(state.range(1)));
  const auto shapes = shapes_of(l);
  const FlakeField field(l.flakes, shapes, false);
  const CoatRays coat(l);
  PairCount hits;
  for (auto _ : state) {
    hits = render_pair(pool, l, [&](const Ray& room) {
      CoatRay r;
      if (!coat(room, r)) return -1.0f;
      FlakeFieldHit hit;
      return field.intersect(r.origin, r.direction, 0.0f, r.length, hit) ? hit.t : 0.0f;
    });
  }
  counters(state, l, hits);
}

BENCHMARK(BM_TracerPair)
    ->ArgNames({"flakes", "threads"})
    ->ArgsProduct({{kBuiltin, kHundredThousand}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TracerPairSized)
    ->ArgNames({"width", "height", "spp"})
    ->Args({640, 480, 1})
    ->Args({640, 480, 16})
    ->Args({1280, 720, 1})
    ->Args({1280, 720, 16})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_FieldPair)
    ->ArgNames({"flakes", "threads"})
    ->ArgsProduct({{kBuiltin, kHundredThousand}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FieldBuild(benchmark::State& state) {
  const Lid& l = lid(static_cast<std::size_t>(state.range(0)));
  const auto shapes = shapes_of(l);
  std::size_t bytes = 0;
  for (auto _ : state) {
    FlakeField field(l.flakes, shapes, false);  // the copy of the list is part of what make_with_flakes pays
    bytes = field.memory_bytes();
    benchmark::DoNotOptimize(field.cell_size());
  }
  state.counters["flakes"] = static_cast<double>(l.flakes.size());
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["bytes/flake"] = static_cast<double>(bytes) / static_cast<double>(l.flakes.size());
}
BENCHMARK(BM_FieldBuild)
    ->ArgName("flakes")
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

#if defined(URUSHI_HAVE_EMBREE)

// The flakes as Embree's oriented discs in the slab frame; the device's memory monitor counts its bytes.
struct EmbreeDiscs {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::atomic<long long> bytes{0}, peak{0};
  EmbreeDiscs(const std::vector<Flake>& flakes, unsigned threads) {
    const std::string config = "threads=" + std::to_string(threads);
    device = rtcNewDevice(config.c_str());
    rtcSetDeviceMemoryMonitorFunction(
        device,
        [](void* self, ssize_t n, bool) {
          auto* d = static_cast<EmbreeDiscs*>(self);
          const long long now = d->bytes += n;
          long long p = d->peak.load();
          while (now > p && !d->peak.compare_exchange_weak(p, now)) {
          }
          return true;
        },
        this);
    scene = rtcNewScene(device);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                          4 * sizeof(float), flakes.size()));
    auto* n = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), flakes.size()));
    for (std::size_t i = 0; i < flakes.size(); ++i) {
      const Flake& f = flakes[i];
      const glm::vec3 normal = f.orientation * glm::vec3(0.0f, 0.0f, 1.0f);
      v[4 * i] = f.centre.x;
      v[4 * i + 1] = f.centre.y;
      v[4 * i + 2] = f.centre.z;
      v[4 * i + 3] = std::max(f.half_axes.x, f.half_axes.y);
      n[3 * i] = normal.x;
      n[3 * i + 1] = normal.y;
      n[3 * i + 2] = normal.z;
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
  }
  ~EmbreeDiscs() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  EmbreeDiscs(const EmbreeDiscs&) = delete;
  EmbreeDiscs& operator=(const EmbreeDiscs&) = delete;
};

void BM_EmbreePair(benchmark::State& state) {
  const Lid& l = lid(static_cast<std::size_t>(state.range(0)));
  const unsigned threads = static_cast<unsigned>(state.range(1));
  ThreadPool pool(threads);
  const EmbreeDiscs discs(l.flakes, threads);
  const CoatRays coat(l);
  PairCount hits;
  for (auto _ : state) {
    hits = render_pair(pool, l, [&](const Ray& room) {
      CoatRay r;
      if (!coat(room, r)) return -1.0f;
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      RTCRayHit rh{};
      rh.ray.org_x = r.origin.x;
      rh.ray.org_y = r.origin.y;
      rh.ray.org_z = r.origin.z;
      rh.ray.dir_x = r.direction.x;
      rh.ray.dir_y = r.direction.y;
      rh.ray.dir_z = r.direction.z;
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = r.length;
      rh.ray.mask = ~0u;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(discs.scene, &context, &rh);
      return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar : 0.0f;
    });
  }
  counters(state, l, hits);
}
BENCHMARK(BM_EmbreePair)
    ->ArgNames({"flakes", "threads"})
    ->ArgsProduct({{kBuiltin, kHundredThousand}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_EmbreeBuild(benchmark::State& state) {
  const Lid& l = lid(static_cast<std::size_t>(state.range(0)));
  long long peak = 0;
  for (auto _ : state) {
    EmbreeDiscs discs(l.flakes, static_cast<unsigned>(state.range(1)));
    peak = discs.peak.load();
    benchmark::DoNotOptimize(discs.scene);
  }
  state.counters["flakes"] = static_cast<double>(l.flakes.size());
  state.counters["peak bytes"] = static_cast<double>(peak);
  state.counters["bytes/flake"] = static_cast<double>(peak) / static_cast<double>(l.flakes.size());
}
BENCHMARK(BM_EmbreeBuild)
    ->ArgNames({"flakes", "threads"})
    ->ArgsProduct({{10'000, 100'000, 1'000'000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

#endif

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
