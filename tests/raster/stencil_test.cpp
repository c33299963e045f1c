// The stencil test (docs/fixed_function.md §21): the ops' arithmetic (saturating and wrapping, under the write
// mask), the comparisons under the value mask, the order of the stencil and depth tests and of fragments within a
// draw, and pictures bit-identical whatever the thread count and instruction set with the stencil on — and the
// same bits as today's with it off or with a stencil state that changes nothing.
#include "core/raster/stencil.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/base/simd_targets.h"
#include "core/raster/rasterizer.h"
#include "core/render/makie_pass.h"

namespace urushi {
namespace {

using raster::apply_stencil_op;
using raster::stencil_passes;

bool same(const ImageRgba8& a, const ImageRgba8& b) {
  return a.size() == b.size() && std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin());
}

std::uint8_t after(StencilOp op, std::uint8_t stored, std::uint8_t ref = 0x5a, std::uint8_t write_mask = 0xff) {
  StencilState s;
  s.ref = ref;
  s.write_mask = write_mask;
  apply_stencil_op(s, op, stored);
  return stored;
}

TEST(Stencil, OpsSaturateOrWrap) {
  EXPECT_EQ(after(StencilOp::kKeep, 7), 7);
  EXPECT_EQ(after(StencilOp::kZero, 7), 0);
  EXPECT_EQ(after(StencilOp::kReplace, 7), 0x5a);
  EXPECT_EQ(after(StencilOp::kIncr, 254), 255);
  EXPECT_EQ(after(StencilOp::kIncr, 255), 255);
  EXPECT_EQ(after(StencilOp::kDecr, 1), 0);
  EXPECT_EQ(after(StencilOp::kDecr, 0), 0);
  EXPECT_EQ(after(StencilOp::kIncrWrap, 255), 0);
  EXPECT_EQ(after(StencilOp::kIncrWrap, 41), 42);
  EXPECT_EQ(after(StencilOp::kDecrWrap, 0), 255);
  EXPECT_EQ(after(StencilOp::kInvert, 0x0f), 0xf0);
}

TEST(Stencil, WriteMaskKeepsTheOtherBits) {
  EXPECT_EQ(after(StencilOp::kReplace, 0xff, 0x00, 0x0f), 0xf0);
  EXPECT_EQ(after(StencilOp::kZero, 0xab, 0, 0x00), 0xab);
  EXPECT_EQ(after(StencilOp::kInvert, 0xa5, 0, 0xf0), 0x55);
  // The saturation is of the whole value, before the mask: 0x0f + 1 = 0x10, of which the low nibble is 0.
  EXPECT_EQ(after(StencilOp::kIncr, 0x0f, 0, 0x0f), 0x00);
  EXPECT_EQ(after(StencilOp::kIncr, 0xff, 0, 0x0f), 0xff);
  EXPECT_EQ(after(StencilOp::kDecrWrap, 0x10, 0, 0x0f), 0x1f);
}

TEST(Stencil, ComparesTheReferenceWithTheStoredValueUnderTheMask) {
  StencilState s;
  s.ref = 3;
  auto passes = [&](StencilFunc f, std::uint8_t stored) {
    s.func = f;
    return stencil_passes(s, stored);
  };
  EXPECT_FALSE(passes(StencilFunc::kNever, 3));
  EXPECT_TRUE(passes(StencilFunc::kAlways, 9));
  EXPECT_TRUE(passes(StencilFunc::kLess, 4));  // ref < stored
  EXPECT_FALSE(passes(StencilFunc::kLess, 3));
  EXPECT_TRUE(passes(StencilFunc::kLequal, 3));
  EXPECT_TRUE(passes(StencilFunc::kGreater, 2));
  EXPECT_FALSE(passes(StencilFunc::kGreater, 3));
  EXPECT_TRUE(passes(StencilFunc::kGequal, 3));
  EXPECT_TRUE(passes(StencilFunc::kEqual, 3));
  EXPECT_TRUE(passes(StencilFunc::kNotequal, 4));
  s.value_mask = 0x01;  // 3 & 1 = 1 against stored & 1
  EXPECT_TRUE(passes(StencilFunc::kEqual, 0xf1));
  EXPECT_FALSE(passes(StencilFunc::kEqual, 0xf2));
}

// A quad over the NDC rectangle [x0, x1] × [y0, y1] at depth z, in one colour.
void add_quad(VertexArrays& a, std::vector<glm::vec3>& positions, std::vector<glm::vec4>& colours,
              std::vector<glm::uvec3>& triangles, float x0, float y0, float x1, float y1, float z, glm::vec4 colour) {
  const auto first = static_cast<unsigned>(positions.size());
  for (const glm::vec3 p : {glm::vec3(x0, y0, z), glm::vec3(x1, y0, z), glm::vec3(x1, y1, z), glm::vec3(x0, y1, z)}) {
    positions.push_back(p);
    colours.push_back(colour);
  }
  triangles.push_back({first, first + 1, first + 2});
  triangles.push_back({first, first + 2, first + 3});
  a.positions = positions;
  a.colours = colours;
  a.triangles = triangles;
}

struct Quads {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec4> colours;
  std::vector<glm::uvec3> triangles;
  VertexArrays arrays;
  Quads& add(float x0, float y0, float x1, float y1, float z, glm::vec4 colour) {
    add_quad(arrays, positions, colours, triangles, x0, y0, x1, y1, z, colour);
    return *this;
  }
};

constexpr std::uint32_t kRed = 0xff0000ffu, kGreen = 0xff00ff00u, kBlue = 0xffff0000u;

class StencilDraws : public ::testing::TestWithParam<int> {};  // samples

// Colour off, the left half marked 1; then a full-screen red quad where the stencil is (not) 1.
TEST_P(StencilDraws, MaskShowsOnlyInsideOrOutside) {
  for (const StencilFunc func : {StencilFunc::kEqual, StencilFunc::kNotequal}) {
    ThreadPool pool(2);
    Rasterizer rasterizer(pool);
    Framebuffer fb(32, 8, Framebuffer::Format::kRgba8, GetParam());
    rasterizer.clear(fb, {0, 0, 0, 0});
    Quads mark, paint;
    mark.add(-1, -1, 0, 1, 0, {0, 1, 0, 1});
    paint.add(-1, -1, 1, 1, 0, {1, 0, 0, 1});
    DrawState s;
    s.colour_write = false;
    s.stencil.enabled = true;
    s.stencil.ref = 1;
    s.stencil.pass = StencilOp::kReplace;
    rasterizer.draw(mark.arrays, s, fb);
    s = {};
    s.stencil.enabled = true;
    s.stencil.func = func;
    s.stencil.ref = 1;
    rasterizer.draw(paint.arrays, s, fb);
    const Framebuffer out = fb.resolve();
    for (int x = 0; x < 32; ++x)
      EXPECT_EQ(out.colour8_row(4)[x], (x < 16) == (func == StencilFunc::kEqual) ? kRed : 0u) << x;
  }
}

// Within one draw, an op changes the test of the fragments after it: two quads over the same pixels, kEqual 0
// with kIncr, so only the first one drawn passes — whether blending is on (in-order quads) or off (the deferred
// pass must keep the order).
TEST_P(StencilDraws, LaterFragmentsSeeEarlierOps) {
  for (const Blend blend : {Blend::kOff, Blend::kAlpha}) {
    ThreadPool pool(3);
    Rasterizer rasterizer(pool);
    Framebuffer fb(96, 80, Framebuffer::Format::kRgba8, GetParam());
    rasterizer.clear(fb, {0, 0, 0, 0});
    Quads quads;
    quads.add(-1, -1, 1, 1, 0, {0, 1, 0, 1}).add(-1, -1, 1, 1, 0, {1, 0, 0, 1});
    DrawState s;
    s.blend = blend;
    s.stencil.enabled = true;
    s.stencil.func = StencilFunc::kEqual;
    s.stencil.pass = StencilOp::kIncr;
    rasterizer.draw(quads.arrays, s, fb);
    const Framebuffer out = fb.resolve();
    for (int y : {0, 40, 79})
      for (int x : {0, 50, 95}) EXPECT_EQ(out.colour8_row(y)[x], kGreen) << x << "," << y;
    for (int k = 0; k < fb.samples(); ++k) {
      const Framebuffer& plane = fb.samples() > 1 ? fb.sample_plane(k) : fb;
      EXPECT_EQ(plane.stencil_row(40)[50], 1);
    }
  }
}

// fail, depth_fail and pass each take their own op; with the depth test off a passing fragment takes `pass`.
TEST_P(StencilDraws, EachOutcomeTakesItsOp) {
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(32, 8, Framebuffer::Format::kRgba8, GetParam());
  rasterizer.clear(fb, {0, 0, 0, 0}, 1.0f, 5);
  Quads near;
  near.add(-1, -1, 0, 1, -0.5f, {0, 0, 1, 1});  // the left half, near
  DrawState s;
  s.depth_test = true;
  rasterizer.draw(near.arrays, s, fb);
  Quads far;
  far.add(-1, -1, 1, 1, 0.5f, {1, 0, 0, 1});
  s.stencil.enabled = true;
  s.stencil.func = StencilFunc::kLequal;  // 5 ≤ stored
  s.stencil.ref = 5;
  s.stencil.fail = StencilOp::kZero;
  s.stencil.depth_fail = StencilOp::kIncr;
  s.stencil.pass = StencilOp::kDecr;
  rasterizer.draw(far.arrays, s, fb);  // left: depth fails → 6; right: passes → 4
  s.stencil.ref = 6;                   // left passes (6 ≤ 6) → 5, right fails (6 > 4) → 0
  s.depth_test = false;
  rasterizer.draw(far.arrays, s, fb);
  const Framebuffer& plane = fb.samples() > 1 ? fb.sample_plane(2) : fb;
  EXPECT_EQ(plane.stencil_row(4)[3], 5);
  EXPECT_EQ(plane.stencil_row(4)[28], 0);
  const Framebuffer out = fb.resolve();
  EXPECT_EQ(out.colour8_row(4)[3], kRed);  // the second far quad, with the depth test off
  EXPECT_EQ(out.colour8_row(4)[28], kRed);
}

INSTANTIATE_TEST_SUITE_P(Samples, StencilDraws, ::testing::Values(1, 4));

TEST(Stencil, ClearFirstClearsTheStencilToo) {
  ThreadPool pool(2);
  Rasterizer rasterizer(pool);
  Framebuffer fb(16, 16);
  fb.ensure_stencil();
  fb.clear_stencil(9);
  Quads q;
  q.add(-1, -1, 1, 1, 0, {0, 0, 1, 1});
  const Rasterizer::ClearValues clear{{0, 0, 0, 0}, 1.0f, 3};
  rasterizer.draw(q.arrays, DrawState{}, fb, &clear);
  EXPECT_EQ(fb.stencil_row(7)[7], 3);
  EXPECT_EQ(fb.colour8_row(7)[7], kBlue);
}

TEST(Stencil, ADrawWithoutItMakesNoStencilPlane) {
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(16, 16, Framebuffer::Format::kRgba8, 4);
  rasterizer.clear(fb, {0, 0, 0, 0}, 1.0f, 7);
  Quads q;
  q.add(-1, -1, 1, 1, 0, {0, 0, 1, 1});
  DrawState s;
  s.stencil.func = StencilFunc::kNever;  // set, but the test is off
  rasterizer.draw(q.arrays, s, fb);
  EXPECT_FALSE(fb.has_stencil());
  EXPECT_EQ(fb.resolve().colour8_row(3)[3], kBlue);
  fb.ensure_stencil();  // made now, it holds the value last cleared to
  EXPECT_EQ(fb.sample_plane(3).stencil_row(3)[3], 7);
}

// The lit makie bowl at 320×240 through a stencil: a band marked first with colour off, then the bowl where the
// band is not, incrementing the stencil where it passes (so its own fragments test against each other).
// `state_only`: the bowl with the stencil test on but a state that changes nothing (ALWAYS, KEEP).
ImageRgba8 render_bowl(unsigned threads, int samples, Blend blend, bool stencil, bool state_only = false) {
  MakiePassOptions options;
  options.width = 320;
  options.height = 240;
  options.texture_size = 256;
  options.light = true;
  options.samples = samples;
  MakiePass scene;
  EXPECT_TRUE(prepare_makie_pass(options, scene).ok());
  scene.state.blend = blend;
  ThreadPool pool(threads);
  Rasterizer rasterizer(pool);
  Framebuffer fb = make_target(scene);
  rasterizer.clear(fb, {0.1f, 0.1f, 0.1f, 1}, 1.0f);
  if (stencil && !state_only) {
    Quads band;
    band.add(-0.3f, -1, 0.1f, 1, 0, {1, 1, 1, 1});
    DrawState mark;
    mark.colour_write = false;
    mark.stencil.enabled = true;
    mark.stencil.ref = 1;
    mark.stencil.pass = StencilOp::kReplace;
    rasterizer.draw(band.arrays, mark, fb);
    scene.state.stencil.enabled = true;
    scene.state.stencil.func = StencilFunc::kNotequal;
    scene.state.stencil.ref = 1;
    scene.state.stencil.value_mask = 0x01;
    scene.state.stencil.pass = StencilOp::kIncrWrap;
    scene.state.stencil.write_mask = 0xfe;  // the count above the mask's bit
  }
  if (state_only) scene.state.stencil.enabled = true;
  rasterizer.draw(scene.mesh, scene.state, fb);
  return fb.to_image();
}

TEST(Stencil, AStencilThatChangesNothingGivesTheSameBits) {
  for (const int samples : {1, 4})
    for (const Blend blend : {Blend::kOff, Blend::kAlpha})
      EXPECT_TRUE(same(render_bowl(2, samples, blend, false), render_bowl(2, samples, blend, true, true)))
          << samples << " samples, blend " << static_cast<int>(blend);
}

TEST(Stencil, PictureIsBitIdenticalWhateverTheThreadCount) {
  for (const int samples : {1, 4})
    for (const Blend blend : {Blend::kOff, Blend::kAlpha}) {
      const ImageRgba8 one = render_bowl(1, samples, blend, true);
      EXPECT_FALSE(same(one, render_bowl(1, samples, blend, false))) << "the stencil changed nothing";
      for (unsigned threads : {2u, 3u})
        EXPECT_TRUE(same(one, render_bowl(threads, samples, blend, true)))
            << threads << " threads, " << samples << " samples, blend " << static_cast<int>(blend);
    }
}

TEST(Stencil, PictureIsBitIdenticalOnEveryInstructionSet) {
  for (const int samples : {1, 4})
    for (const Blend blend : {Blend::kOff, Blend::kAlpha}) {
      const ImageRgba8 dispatched = render_bowl(2, samples, blend, true);
      for (const std::int64_t target : simd::available_targets()) {
        simd::force_target(target);
        const ImageRgba8 on_target = render_bowl(2, samples, blend, true);
        simd::force_target(0);
        EXPECT_TRUE(same(dispatched, on_target)) << simd::target_name(target) << ", " << samples << " samples";
      }
    }
}

}  // namespace
}  // namespace urushi
