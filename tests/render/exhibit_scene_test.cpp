// How a pose becomes a view and lights (core/render/exhibit_scene.h), on the built-in exhibit.
#include "core/render/exhibit_scene.h"

#include <gtest/gtest.h>

#include <memory>

#include "core/base/thread_pool.h"
#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"
#include "core/render/exhibit_renderer.h"

namespace urushi {
namespace {

std::unique_ptr<ExhibitScene> builtin_scene(ThreadPool& pool) {
  auto loaded = load_exhibit(builtin_exhibit());
  EXPECT_TRUE(loaded.ok());
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  EXPECT_TRUE(scene.ok());
  return std::move(*scene);
}

TEST(ExhibitScene, TurningThePieceKeepsTheLightsStillButRaisingTheCameraMovesThem) {
  // The sphere maps live in eye space: they must keep while the turntable turns and change with the camera.
  ThreadPool pool(2);
  auto scene = builtin_scene(pool);
  Pose pose = scene->interaction_settings().home;
  const auto lights_at = [&](const Pose& p) { return scene->lights(p, scene->view(p, 640, 360)); };
  const auto home = lights_at(pose);
  pose.yaw += 40;
  const auto turned = lights_at(pose);
  ASSERT_EQ(home.size(), turned.size());
  for (std::size_t i = 0; i < home.size(); ++i) EXPECT_EQ(home[i].direction, turned[i].direction) << i;
  EXPECT_NE(scene->pieces(pose)[1].model, scene->pieces(scene->interaction_settings().home)[1].model);
  pose.pitch += 10;
  const auto raised = lights_at(pose);
  int room_lights_moved = 0;
  for (std::size_t i = 0; i < home.size(); ++i) room_lights_moved += home[i].direction != raised[i].direction;
  EXPECT_EQ(room_lights_moved, 3) << "the room's three lights move against the camera; its own lamp does not";
  pose.light_yaw = 30;
  const auto offset = lights_at(pose);
  EXPECT_NE(offset[0].direction, raised[0].direction) << "the light gesture turns the room's lights";
}

// quality.anisotropy reaches the kiosk's frame through look(): 16 changes the picture (the makie pieces), and the
// picture is the same at one and two threads.
TEST(ExhibitScene, AnisotropyReachesTheFrame) {
  const auto frame = [](int anisotropy, unsigned threads) {
    ThreadPool pool(threads);
    Exhibit e = builtin_exhibit();
    e.quality.anisotropy = anisotropy;
    auto loaded = load_exhibit(e);
    EXPECT_TRUE(loaded.ok());
    auto scene = ExhibitScene::make(std::move(*loaded), pool);
    EXPECT_TRUE(scene.ok());
    EXPECT_EQ((*scene)->look().quality.anisotropy, anisotropy);
    const Pose pose = (*scene)->interaction_settings().home;
    const SceneView view = (*scene)->view(pose, 320, 180);
    ExhibitRenderer renderer(pool, 128, (*scene)->coat());
    ImageRgba8 out;
    renderer.render((*scene)->pieces(pose), (*scene)->lights(pose, view), view.view, view.projection, (*scene)->look(),
                    320, 180, out);
    return out;
  };
  const auto same = [](const ImageRgba8& a, const ImageRgba8& b) {
    return a.pixels().size() == b.pixels().size() &&
           std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin());
  };
  const ImageRgba8 sixteen = frame(16, 2);
  EXPECT_FALSE(same(frame(1, 2), sixteen));
  EXPECT_TRUE(same(frame(16, 1), sixteen));
}

}  // namespace
}  // namespace urushi
