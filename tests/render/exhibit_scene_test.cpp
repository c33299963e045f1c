// How a pose becomes a view and lights (core/render/exhibit_scene.h), on the built-in exhibit.
#include "core/render/exhibit_scene.h"

#include <gtest/gtest.h>

#include <memory>

#include "core/base/thread_pool.h"
#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"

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

}  // namespace
}  // namespace urushi
