// The ray camera registers with the rasterizer: the point a ray through window position (px, py) hits
// projects back, through the same projection · view and the viewport transform, to (px, py).
#include "core/raytrace/camera.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "core/geometry/shapes.h"
#include "core/raster/camera.h"
#include "core/raytrace/bvh.h"

namespace urushi {
namespace {

glm::dvec2 to_window(const glm::mat4& projection, const glm::mat4& view, glm::vec3 p, int width, int height) {
  const glm::dvec4 clip = glm::dmat4(projection) * glm::dmat4(view) * glm::dvec4(glm::dvec3(p), 1.0);
  return {(clip.x / clip.w + 1.0) * width / 2.0, (clip.y / clip.w + 1.0) * height / 2.0};
}

void expect_registration(const glm::mat4& view, const glm::mat4& projection, int width, int height) {
  TriangleScene scene;
  scene.add(make_bowl(BowlShape::with_triangle_budget(4000)), glm::mat4(1.0f));
  ThreadPool pool(2);
  scene.build(pool);
  const RayCamera camera(view, projection, width, height);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> jitter(0.0f, 1.0f);
  int hits = 0;
  double worst = 0.0;
  for (int j = 0; j < height; j += 3) {
    for (int i = 0; i < width; i += 3) {
      // Pixel centres, and arbitrary positions inside pixels.
      for (glm::vec2 p : {glm::vec2(i + 0.5f, j + 0.5f), glm::vec2(i + jitter(rng), j + jitter(rng))}) {
        const Ray ray = camera.primary(p.x, p.y);
        EXPECT_NEAR(glm::length(ray.direction), 1.0f, 1e-6f);
        Hit hit;
        if (!scene.intersect(ray, hit)) continue;
        ++hits;
        const glm::dvec2 back = to_window(projection, view, ray.origin + hit.t * ray.direction, width, height);
        worst = std::max({worst, std::abs(back.x - p.x), std::abs(back.y - p.y)});
      }
    }
  }
  EXPECT_GT(hits, 500);
  EXPECT_LT(worst, 1e-3) << "pixels";
}

TEST(RayCamera, HitsProjectBackToTheirPixelFromAToolView) {
  ViewSpec spec;
  spec.eye = {0.05f, 0.12f, 0.25f};
  spec.target = {0.0f, 0.03f, 0.0f};
  spec.yaw_degrees = 20.0f;
  spec.pitch_degrees = 10.0f;
  fit_depth_range(spec, {0.0f, 0.034f, 0.0f}, 0.08f);
  expect_registration(model_view_matrix(spec), projection_matrix(spec, 317, 203), 317, 203);
}

TEST(RayCamera, HitsProjectBackToTheirPixelFromTheKioskView) {
  // ExhibitScene::view's arithmetic at the built-in exhibit's home pose, at a kiosk's size.
  const glm::vec3 target(0.0f, 0.04f, 0.0f);
  const float pitch = glm::radians(25.0f), distance = 0.35f;
  const glm::vec3 eye = target + distance * glm::vec3(0.0f, std::sin(pitch), std::cos(pitch));
  const glm::mat4 view = glm::lookAt(eye, target, glm::vec3(0, 1, 0));
  const glm::mat4 projection = glm::perspective(glm::radians(30.0f), 1280.0f / 720.0f, 0.07f, 3.4f);
  expect_registration(view, projection, 1280, 720);
}

TEST(RayCamera, TheCentreRayLooksAtTheTargetFromTheEye) {
  const glm::vec3 eye(0.3f, 0.2f, 0.5f), target(0.0f, 0.05f, 0.0f);
  const RayCamera camera(glm::lookAt(eye, target, glm::vec3(0, 1, 0)),
                         glm::perspective(glm::radians(40.0f), 2.0f, 0.1f, 10.0f), 200, 100);
  const Ray ray = camera.primary(100.0f, 50.0f);
  EXPECT_LT(glm::length(ray.origin - eye), 1e-6f);
  EXPECT_LT(glm::length(ray.direction - glm::normalize(target - eye)), 1e-6f);
  // y is up: the top row of the window looks higher than the bottom row.
  EXPECT_GT(camera.primary(100.0f, 99.5f).direction.y, camera.primary(100.0f, 0.5f).direction.y);
}

}  // namespace
}  // namespace urushi
