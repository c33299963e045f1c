// The kiosk and the tracer lit by an environment: the same bits at any thread count and on every SIMD target,
// the room's maps kept while the piece turns, and the room's light visible in the picture.
#include <gtest/gtest.h>

#include <memory>

#include "core/base/simd_targets.h"
#include "core/base/thread_pool.h"
#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"
#include "core/render/exhibit_scene.h"

namespace urushi {
namespace {

std::unique_ptr<ExhibitScene> gallery_scene(ThreadPool& pool, const char* room = "gallery",
                                            bool transmittance = false) {
  Exhibit e = builtin_exhibit();
  e.quality.coat_transmittance = transmittance;
  if (room) e.environment.file = room;
  auto loaded = load_exhibit(e);
  EXPECT_TRUE(loaded.ok());
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().message);
  return std::move(*scene);
}

ImageRgba8 kiosk_frame(unsigned threads, const char* room = "gallery", bool transmittance = false) {
  ThreadPool pool(threads);
  auto scene = gallery_scene(pool, room, transmittance);
  ExhibitRenderer renderer(pool, 128, scene->coat());
  const Pose pose = scene->interaction_settings().home;
  const SceneView v = scene->view(pose, 192, 108);
  ImageRgba8 image;
  renderer.render(scene->pieces(pose), scene->lights(pose, v), v.view, v.projection, scene->look(pose, v), 192, 108,
                  image);
  return image;
}

TEST(RoomLight, TheKiosksFrameIsTheSameAtAnyThreadCountAndOnEverySimdTarget) {
  const ImageRgba8 one = kiosk_frame(1);
  EXPECT_EQ(kiosk_frame(3), one);
  for (std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    EXPECT_EQ(kiosk_frame(2), one) << simd::target_name(target);
  }
  simd::force_target(0);
  EXPECT_NE(kiosk_frame(2, nullptr), one) << "the room's light shows";
}

// The coat's transmittance, per vertex on the pool (core/render/coat_transmittance.h): the same bits at any
// thread count and on every target, and darker than the Gouraud urushi (1 − F takes 4 % in and 4 % out at least).
TEST(CoatTransmittance, TheSameFrameAtAnyThreadCountAndDarkerUrushi) {
  const ImageRgba8 one = kiosk_frame(1, "gallery", true);
  EXPECT_EQ(kiosk_frame(3, "gallery", true), one);
  for (std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    EXPECT_EQ(kiosk_frame(2, "gallery", true), one) << simd::target_name(target);
  }
  simd::force_target(0);
  const ImageRgba8 gouraud = kiosk_frame(2, "gallery", false);
  long darker = 0, lighter = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    const Rgba8 a = one.pixels()[i], b = gouraud.pixels()[i];
    darker += a.r < b.r;
    lighter += a.r > b.r;
  }
  EXPECT_GT(darker, 20 * lighter) << darker << " darker, " << lighter << " lighter";
}

TEST(RoomLight, TheRoomsMapsKeepWhileThePieceTurnsAndTheLampMoves) {
  ThreadPool pool(2);
  auto scene = gallery_scene(pool);
  ExhibitRenderer renderer(pool, 128, scene->coat());
  Pose pose = scene->interaction_settings().home;
  ImageRgba8 image;
  const auto frame = [&] {
    const SceneView v = scene->view(pose, 96, 54);
    renderer.render(scene->pieces(pose), scene->lights(pose, v), v.view, v.projection, scene->look(pose, v), 96, 54,
                    image);
    return renderer.last_times().sphere_maps_made;
  };
  EXPECT_GT(frame(), 0);
  pose.yaw += 30;
  EXPECT_EQ(frame(), 0);
  // The light gesture turns the lamps, not the room: the room's share in each map is not remade (the maps
  // are, for the lamps), and the room's lights stay where they were.
  const auto before = scene->look(pose, scene->view(pose, 96, 54)).room.glossy;
  pose.light_yaw = 20;
  EXPECT_GT(frame(), 0);
  const auto after = scene->look(pose, scene->view(pose, 96, 54)).room.glossy;
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(before[i].direction, after[i].direction);
  EXPECT_EQ(before.size(), static_cast<std::size_t>(kRoomGlossyLights));
  // The built-in exhibit has four lamps: four of GL's eight lights are the room's.
  EXPECT_EQ(scene->look(pose, scene->view(pose, 96, 54)).room.diffuse.size(), 4u);
}

TEST(RoomLight, TheTracersPictureIsTheSameAtAnyThreadCount) {
  const auto trace = [](unsigned threads) {
    ThreadPool pool(threads);
    auto scene = gallery_scene(pool);
    const Pose pose = scene->interaction_settings().home;
    const SceneView v = scene->view(pose, 64, 36);
    auto tracer = MakieTracer::make(scene->trace_scene(pose, v), pool);
    EXPECT_TRUE(tracer.ok());
    TraceOptions o;
    o.spp = 2;
    o.environment_samples = 2;
    return (*tracer)->render(v.view, v.projection, 64, 36, o, pool);
  };
  const ImageRgbaF one = trace(1);
  EXPECT_EQ(trace(3), one);
}

}  // namespace
}  // namespace urushi
