// Depth textures, ARB_shadow's comparison and eye-linear texgen (docs/fixed_function.md §18): the sampler's
// results on texels of known depth, the depth-only draw, and the shadow-map scenes bit-identical at any thread
// count (the golden tests compare them with llvmpipe and across instruction sets).
#include <gtest/gtest.h>

#include <cstring>

#include "core/raster/rasterizer.h"
#include "core/raster/shadow_sampler.h"
#include "tools/llvmpipe/scenes.h"

namespace urushi {
namespace {

using sampling::f32x4;

// A 2×2 depth texture: 0.2 0.8 on the bottom row, 0.4 0.6 on the top one.
Texture two_by_two() {
  Framebuffer fb(2, 2);
  fb.depth_row(0)[0] = 0.2f;
  fb.depth_row(0)[1] = 0.8f;
  fb.depth_row(1)[0] = 0.4f;
  fb.depth_row(1)[1] = 0.6f;
  auto texture = Texture::from_depth(fb, "test");
  EXPECT_TRUE(texture.ok());
  return std::move(*texture);
}

TEST(DepthTexture, KeepsTheDepthBuffersRowsAndBits) {
  const Texture t = two_by_two();
  EXPECT_EQ(t.format(), Texture::Format::kDepth);
  EXPECT_EQ(t.level_count(), 1);
  EXPECT_EQ(t.level(0).depth[1], 0.8f);
  EXPECT_EQ(t.level(0).depth[2], 0.4f);
}

TEST(ShadowSampler, NearestComparesTheOneTexel) {
  const Texture t = two_by_two();
  const sampling::QuadCoords q{f32x4{0.25f, 0.75f, 0.25f, 0.75f}, f32x4{0.25f, 0.25f, 0.75f, 0.75f}};
  sampling::QuadTexels out;
  auto lequal =
      sampling::select_shadow_sampler(Filter::kNearest, Wrap::kClampToEdge, Wrap::kClampToEdge, ShadowCompare::kLequal);
  lequal(t, q, f32x4{} + 0.5f, 0xF, out);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(out.r[k], (k == 1 || k == 3) ? 1.0f : 0.0f) << k;  // 0.5 <= 0.8, 0.6 only
    EXPECT_EQ(out.g[k], out.r[k]);
    EXPECT_EQ(out.a[k], 1.0f);
  }
  auto gequal =
      sampling::select_shadow_sampler(Filter::kNearest, Wrap::kClampToEdge, Wrap::kClampToEdge, ShadowCompare::kGequal);
  gequal(t, q, f32x4{} + 0.5f, 0xF, out);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(out.r[k], (k == 0 || k == 2) ? 1.0f : 0.0f) << k;
  auto none =
      sampling::select_shadow_sampler(Filter::kNearest, Wrap::kClampToEdge, Wrap::kClampToEdge, ShadowCompare::kNone);
  none(t, q, f32x4{}, 0xF, out);
  EXPECT_EQ(out.r[2], 0.4f);
}

TEST(ShadowSampler, LinearFiltersTheComparisonsNotTheDepths) {
  const Texture t = two_by_two();
  // Between the four texel centres at weights a = 0.25, b = 0.5: only the right column passes r = 0.5.
  const sampling::QuadCoords q{f32x4{} + 0.375f, f32x4{} + 0.5f};
  sampling::QuadTexels out;
  auto lequal =
      sampling::select_shadow_sampler(Filter::kLinear, Wrap::kClampToEdge, Wrap::kClampToEdge, ShadowCompare::kLequal);
  lequal(t, q, f32x4{} + 0.5f, 0xF, out);
  EXPECT_EQ(out.r[0], 0.25f);
  // All four pass: the weights (1 − a) + a per row, as gallivm sums them.
  lequal(t, q, f32x4{} + 0.1f, 0xF, out);
  const float a = 0.25f, row = (1.0f - a) + a;
  EXPECT_EQ(out.r[0], row + (row - row) * 0.5f);
}

TEST(DepthOnlyDraw, WritesDepthAndNoColour) {
  ThreadPool pool(2);
  Rasterizer rasterizer(pool);
  Framebuffer fb(8, 8);
  rasterizer.clear(fb, {0.5f, 0.5f, 0.5f, 1}, 1.0f);
  const std::vector<glm::vec3> positions{{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
  const std::vector<glm::uvec3> triangles{{0, 1, 2}};
  VertexArrays v;
  v.positions = positions;
  v.triangles = triangles;
  DrawState state;
  state.depth_test = true;
  state.colour_write = false;
  rasterizer.draw(v, state, fb);
  EXPECT_EQ(fb.depth_row(0)[0], 0.5f);  // window z of z = 0
  EXPECT_EQ(fb.colour8_row(0)[0], fb.colour8_row(7)[7]);
  EXPECT_EQ(fb.depth_row(7)[7], 1.0f);
}

ImageRgba8 render_scene(const conformance::SceneSetup& setup, unsigned threads) {
  ThreadPool pool(threads);
  Rasterizer rasterizer(pool);
  Framebuffer fb(setup.width, setup.height);
  rasterizer.clear(fb, setup.clear, 1.0f);
  rasterizer.draw(setup.arrays(), setup.state, fb);
  return fb.to_image();
}

TEST(ShadowScenes, SameBitsAtAnyThreadCount) {
  for (const conformance::ConformanceScene& scene : conformance::shadow_scenes()) {
    for (Filter filter : {Filter::kNearest, Filter::kLinear}) {
      conformance::SceneSetup setup;
      ASSERT_TRUE(scene.build(setup).ok());
      setup.set_filter(filter);
      const ImageRgba8 one = render_scene(setup, 1);
      for (unsigned threads : {2u, 3u}) {
        const ImageRgba8 many = render_scene(setup, threads);
        EXPECT_EQ(std::memcmp(one.pixels().data(), many.pixels().data(), one.pixels().size_bytes()), 0)
            << scene.name << " at " << threads << " threads";
      }
    }
  }
}

}  // namespace
}  // namespace urushi
