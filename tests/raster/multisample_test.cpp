// 4× multisampling (docs/fixed_function.md §17): the tie rule holds per sample, the colour is shaded once per
// pixel and triangle, the resolve is the box filter of llvmpipe's blit, and pictures are bit-identical whatever
// the thread count, the instruction set, and whether the fragment stage is deferred or not.
#include "core/raster/multisample.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/base/simd_targets.h"
#include "core/demo/demo_assets.h"
#include "core/raster/rasterizer.h"
#include "core/render/makie_pass.h"

namespace urushi {
namespace {

bool same(const ImageRgba8& a, const ImageRgba8& b) {
  return a.size() == b.size() && std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin());
}

MakiePassOptions small_bowl() {
  MakiePassOptions options;
  options.width = 320;
  options.height = 240;
  options.texture_size = 256;
  options.light = true;
  options.samples = 4;
  return options;
}

// The lit bowl at 4×; `blended`: SRC_ALPHA blending of opaque fragments (the immediate path), which must equal
// no blending.
ImageRgba8 render_bowl(unsigned threads, bool blended = false) {
  MakiePass scene;
  EXPECT_TRUE(prepare_makie_pass(small_bowl(), scene).ok());
  if (blended) {
    scene.state.units[1].texture = nullptr;
    scene.state.units[0].env = TexEnv::kReplace;
    scene.texture = std::move(Texture::from_image(opaque(make_demo_makie_texture(256)), true).value());
    scene.state.units[0].texture = &scene.texture;
  }
  ThreadPool pool(threads);
  Rasterizer rasterizer(pool);
  Framebuffer fb = make_target(scene);
  EXPECT_EQ(fb.samples(), 4);
  draw_makie_pass(rasterizer, scene, fb);
  if (!blended) return fb.to_image();
  const ImageRgba8 deferred = fb.to_image();
  scene.state.blend = Blend::kAlpha;
  draw_makie_pass(rasterizer, scene, fb);
  EXPECT_TRUE(same(deferred, fb.to_image())) << "deferred and immediate shading differ at 4x";
  return deferred;
}

TEST(Multisample, PictureIsBitIdenticalWhateverTheThreadCount) {
  const ImageRgba8 one = render_bowl(1);
  for (unsigned threads : {2u, 3u}) EXPECT_TRUE(same(one, render_bowl(threads))) << threads << " threads";
}

TEST(Multisample, PictureIsBitIdenticalOnEveryInstructionSet) {
  const ImageRgba8 dispatched = render_bowl(2);
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    const ImageRgba8 on_target = render_bowl(2);
    simd::force_target(0);
    EXPECT_TRUE(same(dispatched, on_target)) << simd::target_name(target);
  }
}

TEST(Multisample, DeferredShadingEqualsShadingInOrder) {
  render_bowl(2, true);
}

TEST(Multisample, DiffersFromOneSampleOnlyAtEdges) {
  MakiePassOptions options = small_bowl();
  MakiePass four, one;
  ASSERT_TRUE(prepare_makie_pass(options, four).ok());
  options.samples = 1;
  ASSERT_TRUE(prepare_makie_pass(options, one).ok());
  ThreadPool pool(2);
  Rasterizer rasterizer(pool);
  Framebuffer fb4 = make_target(four), fb1 = make_target(one);
  draw_makie_pass(rasterizer, four, fb4);
  draw_makie_pass(rasterizer, one, fb1);
  const ImageRgba8 a = fb4.to_image(), b = fb1.to_image();
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.pixels().size(); ++i) differ += !(a.pixels()[i] == b.pixels()[i]);
  // Inside the bowl every sample of a pixel is won by the pixel centre's triangle, or a neighbour of the same
  // colour at the centre: most pixels are the same bits.
  EXPECT_GT(differ, 0u);
  EXPECT_LT(differ, a.pixels().size() / 4);
}

// A fan of four triangles filling the viewport around an inner point: with llvmpipe's tie rule each sample
// is hit exactly once, also in the pixels the shared edges cross.
TEST(Multisample, SharedEdgesCoverEverySampleOnce) {
  const int w = 16, h = 16;
  VertexArrays arrays;
  const std::vector<glm::vec3> positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0.13f, -0.29f, 0}};
  const std::vector<glm::uvec3> triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  arrays.positions = positions;
  arrays.triangles = triangles;
  DrawState s;
  s.colour = {64.0f / 255.0f, 0, 0, 0};
  s.blend = Blend::kAdditive;
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h, Framebuffer::Format::kRgba8, 4);
  rasterizer.clear(fb, {0, 0, 0, 0});
  rasterizer.draw(arrays, s, fb);
  for (int k = 0; k < 4; ++k)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(fb.sample_plane(k).colour8_row(y)[x] & 255u, 64u) << k << " " << x << "," << y;
}

// A sample of a pixel is covered exactly where its point is: one edge through the pixel's centre, vertical,
// covers the samples right of it (llvmpipe's positions, x = 0.375, 0.875, 0.125, 0.625).
TEST(Multisample, SamplesSitAtLlvmpipesPositions) {
  const int w = 4, h = 4;
  VertexArrays arrays;
  const float cx = (1.5f / w) * 2 - 1;  // the centre of column 1 in NDC
  const std::vector<glm::vec3> positions = {{cx, -1, 0}, {1, -1, 0}, {1, 1, 0}, {cx, 1, 0}};
  const std::vector<glm::uvec3> triangles = {{0, 1, 2}, {0, 2, 3}};
  arrays.positions = positions;
  arrays.triangles = triangles;
  DrawState s;
  s.colour = {1, 1, 1, 1};
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h, Framebuffer::Format::kRgba8, 4);
  rasterizer.clear(fb, {0, 0, 0, 0});
  rasterizer.draw(arrays, s, fb);
  for (int k = 0; k < 4; ++k) {
    const bool right = raster::kSampleOffsets[k][0] >= 0;  // the centre itself is on a left edge: inside
    EXPECT_EQ(fb.sample_plane(k).colour8_row(2)[1] != 0, right) << "sample " << k;
  }
  // Resolved: two of four samples white, (1 + 1 + 0 + 0)/4 = 0.5 → 128 by round-half-even of 127.5.
  EXPECT_EQ(fb.to_image().row(1)[1].r, 128);
}

TEST(Multisample, ResolveIsTheMeanRoundedToNearest) {
  Framebuffer fb(1, 1, Framebuffer::Format::kRgba8, 4);
  const std::uint32_t values[4] = {10, 11, 11, 11};  // mean 10.75 → 11
  for (int k = 0; k < 4; ++k) fb.sample_plane(k).colour8_row(0)[0] = values[k] | (255u << 24);
  EXPECT_EQ(fb.resolve().colour8_row(0)[0] & 255u, 11u);
  Framebuffer f(1, 1, Framebuffer::Format::kRgbaF, 4);
  for (int k = 0; k < 4; ++k) f.sample_plane(k).colourf_row(0)[0] = {static_cast<float>(k), 0, 0, 1};
  EXPECT_EQ(f.resolve().colourf_row(0)[0].r, 1.5f);
}

TEST(Multisample, OnlyOneAndFourSamplesAreSupported) {
  EXPECT_TRUE(Framebuffer::is_sample_count(1));
  EXPECT_TRUE(Framebuffer::is_sample_count(4));
  for (int n : {0, 2, 3, 8, 16}) EXPECT_FALSE(Framebuffer::is_sample_count(n)) << n;
}

}  // namespace
}  // namespace urushi
