// The screen-space shadow mask's vectorised kernel (core/render/shadow_mask_kernel.h) against the scalar formula it
// replaced, kept here as the reference: the built-in exhibit's depth seen by the camera (odd sizes, so that rows
// end inside a vector), its four lights' maps, the same bits on every instruction set and at any thread count.
#include "core/render/shadow_mask.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/base/simd_targets.h"
#include "core/base/thread_pool.h"
#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"
#include "core/raster/rasterizer.h"
#include "core/render/exhibit_scene.h"

namespace urushi {
namespace {

// ARB_shadow's LINEAR comparison with CLAMP_TO_EDGE, as shadow_sampler.cpp computes it for one fragment.
float lit(const Texture& map, float s, float t, float r) {
  const Texture::Level& level = map.level(0);
  const float w = static_cast<float>(level.width), h = static_cast<float>(level.height);
  const auto coordinate = [](float x, float size) {
    float u = x * size;
    u = u == u ? std::clamp(u, -1073741824.0f, 1073741824.0f) : 0.0f;
    u = std::min(u, size) - 0.5f;
    return std::max(u, 0.0f);
  };
  const float u = coordinate(s, w), v = coordinate(t, h);
  const int i0 = static_cast<int>(std::floor(u)), j0 = static_cast<int>(std::floor(v));
  const float a = u - static_cast<float>(i0), b = v - static_cast<float>(j0);
  const int x0 = std::clamp(i0, 0, level.width - 1), x1 = std::clamp(i0 + 1, 0, level.width - 1);
  const int y0 = std::clamp(j0, 0, level.height - 1), y1 = std::clamp(j0 + 1, 0, level.height - 1);
  const float* d = level.depth.data();
  const auto pass = [&](int x, int y) { return r <= d[static_cast<std::size_t>(y) * level.width + x]; };
  const float row0 = (pass(x0, y0) ? 1.0f - a : 0.0f) + (pass(x1, y0) ? a : 0.0f);
  const float row1 = (pass(x0, y1) ? 1.0f - a : 0.0f) + (pass(x1, y1) ? a : 0.0f);
  return row0 + (row1 - row0) * b;
}

// The mask of shadow_mask.h, one pixel at a time.
void reference_masks(Framebuffer& picture, const glm::mat4& projection, std::span<const LightShadow> shadows) {
  const glm::mat4 unproject = glm::inverse(projection);
  const int width = picture.width(), height = picture.height();
  const float sx = 2.0f / static_cast<float>(width), sy = 2.0f / static_cast<float>(height);
  std::vector<glm::vec4> eyes(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  std::vector<glm::vec3> points(eyes.size());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      const glm::vec4 clip((static_cast<float>(x) + 0.5f) * sx - 1.0f, (static_cast<float>(y) + 0.5f) * sy - 1.0f,
                           picture.depth_row(y)[x] * 2.0f - 1.0f, 1.0f);
      eyes[i] = unproject * clip;
      points[i] = glm::vec3(eyes[i]) / eyes[i].w;
    }
  const auto at = [&](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  };
  const auto tangent = [&](int x, int y, int dx, int dy, const glm::vec3& p) {
    const glm::vec3 a = points[at(std::max(x - dx, 0), std::max(y - dy, 0))];
    const glm::vec3 b = points[at(std::min(x + dx, width - 1), std::min(y + dy, height - 1))];
    return std::abs(b.z - p.z) <= std::abs(a.z - p.z) ? b - p : p - a;
  };
  for (int y = 0; y < height; ++y) {
    RgbaF* colour = picture.colourf_row(y);
    for (int x = 0; x < width; ++x) {
      if (!(picture.depth_row(y)[x] < 1.0f)) continue;
      const glm::vec4 eye = eyes[at(x, y)];
      const glm::vec3 p = points[at(x, y)];
      glm::vec3 n = glm::cross(tangent(x, y, 1, 0, p), tangent(x, y, 0, 1, p));
      if (glm::dot(n, p) > 0.0f) n = -n;
      const float length = glm::length(n);
      if (!(length > 0.0f)) continue;
      n /= length;
      float total = 0.0f, hidden = 0.0f;
      for (const LightShadow& shadow : shadows) {
        const float part = shadow.radiance * std::max(glm::dot(n, shadow.towards), 0.0f);
        total += part;
        if (part <= 0.0f || !shadow.casts) continue;
        const auto& planes = shadow.map.eye_planes;
        const float q = glm::dot(planes[3], eye);
        if (!(q != 0.0f)) continue;
        const float l = lit(shadow.map.texture, glm::dot(planes[0], eye) / q, glm::dot(planes[1], eye) / q,
                            glm::dot(planes[2], eye) / q);
        hidden += part * (1.0f - l);
      }
      if (!(total > 0.0f) || hidden <= 0.0f) continue;
      const float mask = std::clamp(1.0f - hidden / total, 0.0f, 1.0f);
      colour[x].r *= mask;
      colour[x].g *= mask;
      colour[x].b *= mask;
    }
  }
}

bool same_colours(const Framebuffer& a, const Framebuffer& b) {
  for (int y = 0; y < a.height(); ++y)
    if (std::memcmp(a.colourf_row(y), b.colourf_row(y), sizeof(RgbaF) * static_cast<std::size_t>(a.width())) != 0)
      return false;
  return true;
}

TEST(ShadowMask, TheKernelIsTheScalarFormulaOnEveryTargetAndThreadCount) {
  ThreadPool pool(2);
  auto loaded = load_exhibit(builtin_exhibit());
  ASSERT_TRUE(loaded.ok());
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  ASSERT_TRUE(scene.ok());
  Rasterizer rasterizer(pool);
  for (const auto& [width, height] : {std::pair{333, 187}, std::pair{64, 1}}) {
    Pose pose = (*scene)->interaction_settings().home;
    pose.yaw = 23.0;
    const SceneView view = (*scene)->view(pose, width, height);
    const std::vector<RenderPiece> pieces = (*scene)->pieces(pose);
    const std::vector<SphereLight> lights = (*scene)->lights(pose, view);
    std::vector<LightShadow> shadows(lights.size() + 1);
    for (std::size_t i = 0; i < lights.size(); ++i) {
      set_light(lights[i], lights[i].direction, shadows[i]);
      render_key_shadow(rasterizer, pieces, view.view, lights[i].direction, 512, shadows[i].map);
    }
    set_light(lights[0], glm::vec3(0.3f, 0.9f, 0.1f), shadows.back());  // a room's light: a share, no map
    shadows.back().casts = false;
    // The camera's depth, and a colour that varies, so that a pixel scaled twice or not at all shows.
    Framebuffer drawn(width, height, Framebuffer::Format::kRgbaF);
    DrawState state;
    state.projection = view.projection;
    state.depth_test = true;
    state.colour_write = false;
    const Rasterizer::ClearValues clear{{0, 0, 0, 1}, 1.0f};
    const Rasterizer::ClearValues* first = &clear;
    for (const RenderPiece& piece : pieces) {
      state.model_view = view.view * piece.model;
      rasterizer.draw(*piece.mesh, state, drawn, first);
      first = nullptr;
    }
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        drawn.colourf_row(y)[x] = {0.25f + 0.001f * static_cast<float>(x), 1.5f, 0.01f * static_cast<float>(y), 1.0f};
    Framebuffer expected = drawn;
    reference_masks(expected, view.projection, shadows);
    int shadowed = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) shadowed += expected.colourf_row(y)[x].g < 1.5f;
    if (height > 1) {
      EXPECT_GT(shadowed, width * height / 100) << "the pieces' shadows are in the frame";
    }
    for (const unsigned threads : {1u, 3u}) {
      ThreadPool other(threads);
      Framebuffer picture = drawn;
      apply_shadow_masks(picture, view.projection, shadows, other);
      EXPECT_TRUE(same_colours(picture, expected)) << width << " " << threads;
    }
    for (const std::int64_t target : simd::available_targets()) {
      simd::force_target(target);
      Framebuffer picture = drawn;
      apply_shadow_masks(picture, view.projection, shadows, pool);
      simd::force_target(0);
      EXPECT_TRUE(same_colours(picture, expected)) << width << " " << simd::target_name(target);
    }
  }
}

// At kShadowMinShare the built-in exhibit's light from the camera (8 % of the lamps' radiance) casts no shadow; the
// other three do.
TEST(ShadowMask, OnlyLampsWithARealShareCastShadows) {
  ThreadPool pool(1);
  auto loaded = load_exhibit(builtin_exhibit());
  ASSERT_TRUE(loaded.ok());
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  ASSERT_TRUE(scene.ok());
  const Pose pose = (*scene)->interaction_settings().home;
  const std::vector<SphereLight> lights = (*scene)->lights(pose, (*scene)->view(pose, 64, 36));
  ASSERT_EQ(lights.size(), 4u);
  std::vector<LightShadow> lamps(lights.size());
  for (std::size_t i = 0; i < lights.size(); ++i) set_light(lights[i], lights[i].direction, lamps[i]);
  choose_casting_lamps(lamps, kShadowMinShare);
  EXPECT_TRUE(lamps[0].casts && lamps[1].casts && lamps[2].casts);
  EXPECT_FALSE(lamps[3].casts);
  choose_casting_lamps(lamps, 0.0f);
  EXPECT_TRUE(lamps[3].casts) << "0: every lamp casts";
  std::vector<LightShadow> alone(1);
  set_light(lights[3], lights[3].direction, alone[0]);
  choose_casting_lamps(alone, 0.5f);
  EXPECT_TRUE(alone[0].casts) << "a lamp alone has all the radiance";
}

}  // namespace
}  // namespace urushi
