// Google Benchmark of the room's light in the kiosk (issue 21, items 5 and 6), on the built-in exhibit with the
// gallery, 2 threads: the room's share of the sphere maps (the coat's and the gold's), remade for each count of
// median-cut lights as when the camera's pitch changes, and the coat's transmittance computed per vertex for
// every piece (what each frame costs while the piece turns); and the maps as the kiosk makes them, the coat's
// share by the split sum.
//   bench_room --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>

#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"
#include "core/render/coat_transmittance.h"
#include "core/render/exhibit_scene.h"

namespace urushi {
namespace {

std::unique_ptr<ExhibitScene> gallery(ThreadPool& pool) {
  Exhibit e = builtin_exhibit();
  e.environment.file = "gallery";
  auto loaded = load_exhibit(e);
  if (!loaded) return nullptr;
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  return scene ? std::move(*scene) : nullptr;
}

void BM_RoomSphereMaps(benchmark::State& state) {
  ThreadPool pool(2);
  auto scene = gallery(pool);
  if (!scene) return state.SkipWithError("cannot load the gallery exhibit");
  const RoomLightCut cut = cut_room_light(*scene->environment(), 4, static_cast<int>(state.range(0)));
  ExhibitRenderer renderer(pool, 256, scene->coat());
  Pose pose = scene->interaction_settings().home;
  ImageRgba8 image;
  double maps_ms = 0;
  int frames = 0;
  for (auto _ : state) {
    pose.pitch = frames % 2 ? 20.0 : 21.0;  // the camera turns against the room: its share is remade
    const SceneView v = scene->view(pose, 64, 36);
    RenderLook look = scene->look();
    look.room = room_light_in_eye(cut, glm::mat3(v.view), glm::mat3(1.0f));
    renderer.render(scene->pieces(pose), scene->lights(pose, v), v.view, v.projection, look, 64, 36, image);
    maps_ms += renderer.last_times().sphere_maps_ms;
    ++frames;
  }
  state.counters["sphere_maps_ms"] = maps_ms / frames;
}
BENCHMARK(BM_RoomSphereMaps)->Arg(16)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

// As the kiosk makes them: the gold's share by the 64 lights, the coat's by the split sum (room_light.h).
void BM_RoomSphereMapsAsTheKiosk(benchmark::State& state) {
  ThreadPool pool(2);
  auto scene = gallery(pool);
  if (!scene) return state.SkipWithError("cannot load the gallery exhibit");
  ExhibitRenderer renderer(pool, 256, scene->coat());
  Pose pose = scene->interaction_settings().home;
  ImageRgba8 image;
  double maps_ms = 0;
  int frames = 0;
  for (auto _ : state) {
    pose.pitch = frames % 2 ? 20.0 : 21.0;
    const SceneView v = scene->view(pose, 64, 36);
    renderer.render(scene->pieces(pose), scene->lights(pose, v), v.view, v.projection, scene->look(pose, v), 64, 36,
                    image);
    maps_ms += renderer.last_times().sphere_maps_ms;
    ++frames;
  }
  state.counters["sphere_maps_ms"] = maps_ms / frames;
}
BENCHMARK(BM_RoomSphereMapsAsTheKiosk)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CoatTransmittancePerVertex(benchmark::State& state) {
  ThreadPool pool(2);
  auto scene = gallery(pool);
  if (!scene) return state.SkipWithError("cannot load the gallery exhibit");
  const Pose pose = scene->interaction_settings().home;
  const SceneView v = scene->view(pose, 1280, 720);
  const std::vector<SphereLight> lights = scene->lights(pose, v);
  std::vector<SphereLight> all = lights;
  const RenderLook look = scene->look(pose, v);
  all.insert(all.end(), look.room.diffuse.begin(), look.room.diffuse.end());
  const ClearCoat coat = scene->coat();
  std::vector<glm::vec4> colours;
  std::size_t vertices = 0;
  for (auto _ : state) {
    vertices = 0;
    for (const RenderPiece& p : scene->pieces(pose)) {
      coated_urushi_colours(*p.mesh, v.view * p.model, all, look.ambient, coat.tint, coat.ior, pool, colours);
      vertices += colours.size();
      benchmark::DoNotOptimize(colours.data());
    }
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["lights"] = static_cast<double>(all.size());
}
BENCHMARK(BM_CoatTransmittancePerVertex)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace urushi

BENCHMARK_MAIN();
