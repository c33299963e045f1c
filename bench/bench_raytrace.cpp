// Google Benchmark of core/raytrace on the built-in exhibit (the jewellery box, cup and tray, ~81k triangles)
// from its home camera at 1280×720: the BVH build, primary rays (one per pixel centre, through render_tiles,
// as the ground-truth renderer traces them) and shadow rays from the primary hits towards the key light —
// and, when CMake finds Embree 3, the same with Embree (rtcIntersect1/rtcOccluded1 per ray, and rtcIntersect8
// packets of 8 pixels of a row), so that "own BVH or Embree" is decided by measurement. Timings on shared
// machines are noisy: interleave the runs and read the medians,
//   bench_raytrace --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
//                  --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/gtc/matrix_transform.hpp>

#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"
#include "core/raytrace/bvh.h"
#include "core/raytrace/camera.h"
#include "core/raytrace/makie_tracer.h"
#include "core/raytrace/tiles.h"
#include "core/render/exhibit_scene.h"

#if defined(URUSHI_HAVE_EMBREE)
#include <embree3/rtcore.h>
#endif

namespace urushi {
namespace {

constexpr int kWidth = 1280, kHeight = 720;

struct BenchScene {
  std::vector<Mesh> meshes;  // in world space
  glm::mat4 view{1.0f}, projection{1.0f};
  glm::vec3 light{0.0f, 1.0f, 0.0f};  // towards the key light
  std::size_t triangles = 0;
};

// The built-in exhibit at the kiosk's home pose, with ExhibitScene::view's arithmetic.
const BenchScene& bench_scene() {
  static const BenchScene scene = [] {
    BenchScene s;
    Result<LoadedExhibit> loaded = load_exhibit(builtin_exhibit());
    if (!loaded) {
      std::fprintf(stderr, "%s\n", loaded.error().message.c_str());
      std::exit(1);
    }
    for (const LoadedPiece& piece : loaded->pieces) {
      Mesh world = *piece.mesh;
      transform(world, piece.model);
      s.triangles += world.triangles.size();
      s.meshes.push_back(std::move(world));
    }
    const Camera& camera = loaded->exhibit.camera;
    const float yaw = glm::radians(camera.home_yaw_deg), pitch = glm::radians(camera.home_pitch_deg);
    const glm::vec3 eye =
        camera.target + camera.home_distance * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                                         std::cos(pitch) * std::cos(yaw));
    s.view = glm::lookAt(eye, camera.target, glm::vec3(0, 1, 0));
    s.projection = glm::perspective(glm::radians(camera.fov_deg), static_cast<float>(kWidth) / kHeight,
                                    std::max(0.01f, camera.home_distance * 0.2f), camera.home_distance * 4.0f + 2.0f);
    for (const ExhibitLight& light : loaded->exhibit.lights) {
      if (light.kind == ExhibitLight::Kind::kDirectional && light.frame == ExhibitLight::Frame::kRoom) {
        s.light = glm::normalize(light.direction);
        break;
      }
    }
    return s;
  }();
  return scene;
}

TriangleScene build_own(ThreadPool& pool) {
  TriangleScene scene;
  for (const Mesh& mesh : bench_scene().meshes) scene.add(mesh, glm::mat4(1.0f));
  scene.build(pool);
  return scene;
}

// Shadow rays from the primary hit points: the origin pulled back towards the eye by 0.1 mm so that the ray
// does not start behind its own surface.
std::vector<Ray> shadow_rays(const TriangleScene& scene) {
  const RayCamera camera(bench_scene().view, bench_scene().projection, kWidth, kHeight);
  std::vector<Ray> rays;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const Ray primary = camera.primary(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      Hit hit;
      if (!scene.intersect(primary, hit)) continue;
      Ray shadow;
      shadow.origin = primary.origin + (hit.t - 1e-4f) * primary.direction;
      shadow.direction = bench_scene().light;
      rays.push_back(shadow);
    }
  }
  return rays;
}

const std::vector<Ray>& bench_shadow_rays() {
  static const std::vector<Ray> rays = [] {
    ThreadPool pool(1);
    return shadow_rays(build_own(pool));
  }();
  return rays;
}

constexpr std::size_t kShadowChunk = 4096;

void BM_OwnBuild(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    TriangleScene scene = build_own(pool);
    bytes = scene.memory_bytes();
    benchmark::DoNotOptimize(scene.nodes().data());
  }
  state.counters["triangles"] = static_cast<double>(bench_scene().triangles);
  state.counters["bytes/tri"] = static_cast<double>(bytes) / static_cast<double>(bench_scene().triangles);
}

void BM_OwnPrimary(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  const TriangleScene scene = build_own(pool);
  const RayCamera camera(bench_scene().view, bench_scene().projection, kWidth, kHeight);
  std::size_t hits = 0;
  for (auto _ : state) {
    const ImageRgbaF image =
        render_tiles(pool, kWidth, kHeight, 1, [&](int, int, std::span<const glm::vec2> s, unsigned) {
          Hit hit;
          const bool found = scene.intersect(camera.primary(s[0].x, s[0].y), hit);
          return RgbaF{found ? hit.t : 0.0f, 0.0f, 0.0f, found ? 1.0f : 0.0f};
        });
    hits = 0;
    for (const RgbaF& p : image.pixels()) hits += p.a > 0.0f;
  }
  state.counters["hits"] = static_cast<double>(hits);
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(kWidth * kHeight), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_OwnShadow(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  const TriangleScene scene = build_own(pool);
  const std::vector<Ray>& rays = bench_shadow_rays();
  std::vector<std::uint32_t> blocked((rays.size() + kShadowChunk - 1) / kShadowChunk);
  for (auto _ : state) {
    pool.parallel_for(blocked.size(), [&](std::size_t chunk, unsigned) {
      std::uint32_t n = 0;
      for (std::size_t i = chunk * kShadowChunk; i < std::min(rays.size(), (chunk + 1) * kShadowChunk); ++i) {
        n += scene.occluded(rays[i]);
      }
      blocked[chunk] = n;
    });
  }
  std::size_t total = 0;
  for (std::uint32_t n : blocked) total += n;
  state.counters["occluded"] = static_cast<double>(total);
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(rays.size()), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_OwnBuild)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OwnPrimary)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OwnShadow)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// A whole makie frame of the built-in exhibit as `urushi trace` renders it (1280×720, home pose, shadow rays to
// its four lights, the BRDFs evaluated per sample): the BVH build excluded, the frame from rays to radiance.
void BM_MakieFrame(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(1)));
  static std::unique_ptr<ExhibitScene> exhibit = [&] {
    auto loaded = load_exhibit(builtin_exhibit());
    auto scene = ExhibitScene::make(std::move(*loaded), pool);
    return std::move(*scene);
  }();
  const Pose pose = exhibit->interaction_settings().home;
  const SceneView view = exhibit->view(pose, kWidth, kHeight);
  auto tracer = MakieTracer::make(exhibit->trace_scene(pose, view), pool);
  TraceOptions options;
  options.spp = static_cast<int>(state.range(0));
  for (auto _ : state) {
    ImageRgbaF frame = (*tracer)->render(view.view, view.projection, kWidth, kHeight, options, pool);
    benchmark::DoNotOptimize(frame.pixels().data());
  }
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(kWidth) * kHeight * options.spp,
                                                   benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MakieFrame)
    ->ArgNames({"spp", "threads"})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({16, 2})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

#if defined(URUSHI_HAVE_EMBREE)

struct EmbreeScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  explicit EmbreeScene(unsigned threads) {
    const std::string config = "threads=" + std::to_string(threads);
    device = rtcNewDevice(config.c_str());
    scene = rtcNewScene(device);
    for (const Mesh& mesh : bench_scene().meshes) {
      RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), mesh.positions.size()));
      for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        v[3 * i] = mesh.positions[i].x;
        v[3 * i + 1] = mesh.positions[i].y;
        v[3 * i + 2] = mesh.positions[i].z;
      }
      auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
      for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        t[3 * i] = mesh.triangles[i].x;
        t[3 * i + 1] = mesh.triangles[i].y;
        t[3 * i + 2] = mesh.triangles[i].z;
      }
      rtcCommitGeometry(geometry);
      rtcAttachGeometry(scene, geometry);
      rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(scene);
  }
  ~EmbreeScene() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
};

RTCRayHit embree_ray(const Ray& ray) {
  RTCRayHit rh{};
  rh.ray.org_x = ray.origin.x;
  rh.ray.org_y = ray.origin.y;
  rh.ray.org_z = ray.origin.z;
  rh.ray.dir_x = ray.direction.x;
  rh.ray.dir_y = ray.direction.y;
  rh.ray.dir_z = ray.direction.z;
  rh.ray.tnear = ray.t_min;
  rh.ray.tfar = ray.t_max;
  rh.ray.mask = ~0u;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

void BM_EmbreeBuild(benchmark::State& state) {
  for (auto _ : state) {
    EmbreeScene scene(static_cast<unsigned>(state.range(0)));
    benchmark::DoNotOptimize(scene.scene);
  }
}

void BM_EmbreePrimary1(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  const EmbreeScene scene(static_cast<unsigned>(state.range(0)));
  const RayCamera camera(bench_scene().view, bench_scene().projection, kWidth, kHeight);
  std::size_t hits = 0;
  for (auto _ : state) {
    const ImageRgbaF image =
        render_tiles(pool, kWidth, kHeight, 1, [&](int, int, std::span<const glm::vec2> s, unsigned) {
          RTCIntersectContext context;
          rtcInitIntersectContext(&context);
          RTCRayHit rh = embree_ray(camera.primary(s[0].x, s[0].y));
          rtcIntersect1(scene.scene, &context, &rh);
          const bool found = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
          return RgbaF{found ? rh.ray.tfar : 0.0f, 0.0f, 0.0f, found ? 1.0f : 0.0f};
        });
    hits = 0;
    for (const RgbaF& p : image.pixels()) hits += p.a > 0.0f;
  }
  state.counters["hits"] = static_cast<double>(hits);
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(kWidth * kHeight), benchmark::Counter::kIsIterationInvariantRate);
}

// Packets of 8 horizontally adjacent pixel centres, rows split over the pool.
void BM_EmbreePrimary8(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  const EmbreeScene scene(static_cast<unsigned>(state.range(0)));
  const RayCamera camera(bench_scene().view, bench_scene().projection, kWidth, kHeight);
  std::vector<std::uint32_t> row_hits(kHeight);
  for (auto _ : state) {
    pool.parallel_for(kHeight, [&](std::size_t y, unsigned) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      std::uint32_t n = 0;
      for (int x0 = 0; x0 < kWidth; x0 += 8) {
        alignas(32) int valid[8];
        alignas(32) RTCRayHit8 packet;
        for (int k = 0; k < 8; ++k) {
          valid[k] = -1;
          const Ray r = camera.primary(static_cast<float>(x0 + k) + 0.5f, static_cast<float>(y) + 0.5f);
          packet.ray.org_x[k] = r.origin.x;
          packet.ray.org_y[k] = r.origin.y;
          packet.ray.org_z[k] = r.origin.z;
          packet.ray.dir_x[k] = r.direction.x;
          packet.ray.dir_y[k] = r.direction.y;
          packet.ray.dir_z[k] = r.direction.z;
          packet.ray.tnear[k] = r.t_min;
          packet.ray.tfar[k] = r.t_max;
          packet.ray.mask[k] = ~0u;
          packet.ray.time[k] = 0.0f;
          packet.ray.flags[k] = 0;
          packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect8(valid, scene.scene, &context, &packet);
        for (int k = 0; k < 8; ++k) n += packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      }
      row_hits[y] = n;
    });
  }
  std::size_t hits = 0;
  for (std::uint32_t n : row_hits) hits += n;
  state.counters["hits"] = static_cast<double>(hits);
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(kWidth * kHeight), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_EmbreeShadow1(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  const EmbreeScene scene(static_cast<unsigned>(state.range(0)));
  const std::vector<Ray>& rays = bench_shadow_rays();
  std::vector<std::uint32_t> blocked((rays.size() + kShadowChunk - 1) / kShadowChunk);
  for (auto _ : state) {
    pool.parallel_for(blocked.size(), [&](std::size_t chunk, unsigned) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      std::uint32_t n = 0;
      for (std::size_t i = chunk * kShadowChunk; i < std::min(rays.size(), (chunk + 1) * kShadowChunk); ++i) {
        RTCRay ray = embree_ray(rays[i]).ray;
        rtcOccluded1(scene.scene, &context, &ray);
        n += ray.tfar < 0.0f;  // Embree marks an occluded ray by tfar = -inf
      }
      blocked[chunk] = n;
    });
  }
  std::size_t total = 0;
  for (std::uint32_t n : blocked) total += n;
  state.counters["occluded"] = static_cast<double>(total);
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(rays.size()), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_EmbreeBuild)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EmbreePrimary1)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EmbreePrimary8)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EmbreeShadow1)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

#endif

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
