// Properties of the rasterizer that hold whatever the reference: watertight coverage with llvmpipe's tie rule,
// clipping that never wraps or crashes, perspective-correct interpolation, and pictures that are bit-identical
// whatever the thread count and whether the fragment stage is deferred or not.
#include "core/raster/rasterizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <random>

#include "core/base/simd_targets.h"
#include "core/demo/demo_assets.h"
#include "core/render/makie_pass.h"

namespace urushi {
namespace {

struct Geometry {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec4> colours;
  std::vector<glm::uvec3> triangles;
  VertexArrays arrays() const {
    VertexArrays a;
    a.positions = positions;
    a.colours = colours;
    a.triangles = triangles;
    return a;
  }
};

// Window coordinates (pixels, y up) to NDC for a w×h target, so tests can place vertices on pixel centres.
glm::vec3 window(float x, float y, int w, int h) {
  return {x / static_cast<float>(w) * 2.0f - 1.0f, y / static_cast<float>(h) * 2.0f - 1.0f, 0.0f};
}

DrawState counting_state() {
  DrawState s;  // identity matrices: positions are NDC
  s.colour = {1.0f / 255.0f, 0, 0, 0};
  s.blend = Blend::kAdditive;
  return s;
}

int red(const Framebuffer& fb, int x, int y) {
  return static_cast<int>(fb.colour8_row(y)[x] & 255u);
}

TEST(Coverage, TieRuleIncludesLeftAndBottomEdgesOnly) {
  const int w = 8, h = 8;
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h);
  Geometry g;
  // Vertices on pixel centres: every edge passes through centres.
  g.positions = {window(1.5f, 1.5f, w, h), window(5.5f, 1.5f, w, h), window(1.5f, 5.5f, w, h)};
  g.colours.assign(3, {1.0f / 255.0f, 0, 0, 0});
  g.triangles = {{0, 1, 2}};
  rasterizer.draw(g.arrays(), counting_state(), fb);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      // Left edge x = 1.5 and bottom edge y = 1.5 are in; the hypotenuse (i + j = 6 at centres) is out.
      bool expected = i >= 1 && j >= 1 && i + j < 6;
      EXPECT_EQ(red(fb, i, j), expected ? 1 : 0) << "pixel " << i << "," << j;
    }
}

TEST(Coverage, TwoTrianglesOfASquareCoverEachCentreOnce) {
  const int w = 8, h = 8;
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h);
  Geometry g;
  g.positions = {window(1.5f, 1.5f, w, h), window(5.5f, 1.5f, w, h), window(5.5f, 5.5f, w, h),
                 window(1.5f, 5.5f, w, h)};
  g.colours.assign(4, {1.0f / 255.0f, 0, 0, 0});
  g.triangles = {{0, 1, 3}, {1, 2, 3}};
  rasterizer.draw(g.arrays(), counting_state(), fb);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      bool inside = i >= 1 && i <= 4 && j >= 1 && j <= 4;  // [1.5, 5.5) in both axes
      EXPECT_EQ(red(fb, i, j), inside ? 1 : 0) << "pixel " << i << "," << j;
    }
}

// A jittered grid of triangles of both windings, larger than the screen: every pixel is hit exactly once.
TEST(Coverage, JitteredMeshIsWatertight) {
  const int w = 203, h = 117, n = 37;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> jitter(-0.25f, 0.25f);  // small enough that no cell folds over
  Geometry g;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      bool border = i == 0 || j == 0 || i == n || j == n;
      float x = -1.3f + 2.6f * (static_cast<float>(i) + (border ? 0.0f : jitter(rng))) / n;
      float y = -1.3f + 2.6f * (static_cast<float>(j) + (border ? 0.0f : jitter(rng))) / n;
      // Some vertices snapped exactly onto pixel centres and edges, to exercise ties.
      if ((i + j) % 5 == 0) {
        x = (std::round((x + 1) * w / 2 - 0.5f) + 0.5f) / (w / 2.0f) - 1;
        y = (std::round((y + 1) * h / 2 - 0.5f) + 0.5f) / (h / 2.0f) - 1;
      }
      g.positions.push_back({x, y, 0.0f});
    }
  g.colours.assign(g.positions.size(), {1.0f / 255.0f, 0, 0, 0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      unsigned a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      bool flip = (i * 7 + j * 3) % 4 == 0;  // clockwise triangles too
      if ((i + j) % 2) {
        g.triangles.push_back(flip ? glm::uvec3(a, c, b) : glm::uvec3(a, b, c));
        g.triangles.push_back(flip ? glm::uvec3(b, c, d) : glm::uvec3(b, d, c));
      } else {
        g.triangles.push_back(flip ? glm::uvec3(a, d, b) : glm::uvec3(a, b, d));
        g.triangles.push_back(flip ? glm::uvec3(a, c, d) : glm::uvec3(a, d, c));
      }
    }
  ThreadPool pool(2);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h);
  rasterizer.draw(g.arrays(), counting_state(), fb);
  int wrong = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (red(fb, x, y) != 1 && wrong < 10) ADD_FAILURE() << "pixel " << x << "," << y << " hit " << red(fb, x, y);
      wrong += red(fb, x, y) != 1;
    }
  EXPECT_EQ(wrong, 0);
}

TEST(Clipping, HugeTriangleCoversTheScreenOnce) {
  const int w = 64, h = 48;
  Geometry g;
  g.positions = {{-1e6f, -1e6f, 0.0f}, {1e6f, -1e6f, 0.0f}, {0.0f, 1e6f, 0.0f}};
  g.colours.assign(3, {1.0f / 255.0f, 0, 0, 0});
  g.triangles = {{0, 1, 2}};
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h);
  rasterizer.draw(g.arrays(), counting_state(), fb);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ASSERT_EQ(red(fb, x, y), 1) << x << "," << y;
}

// The same through the deferred path (blending off, depth test on), whose huge-triangle coverage is 64-bit.
TEST(Clipping, HugeTriangleIsDrawnByTheDeferredPass) {
  const int w = 96, h = 80;
  Geometry g;
  g.positions = {{-1e5f, -1e5f, 0.5f}, {1e5f, -1e5f, 0.5f},  {0.0f, 1e5f, 0.5f},
                 window(10, 10, w, h), window(30, 10, w, h), window(10, 30, w, h)};
  g.colours = {{0, 1, 0, 1}, {0, 1, 0, 1}, {0, 1, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}};
  g.positions[3].z = g.positions[4].z = g.positions[5].z = 0.9f;  // behind the huge one
  g.triangles = {{0, 1, 2}, {3, 4, 5}};
  DrawState s;
  s.depth_test = true;
  ThreadPool pool(2);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h);
  rasterizer.draw(g.arrays(), s, fb);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ASSERT_EQ(fb.colour8_row(y)[x], 0xFF00FF00u) << x << "," << y;
}

TEST(Clipping, BadVerticesAreDroppedWithoutHarm) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  Geometry g;
  g.positions = {{nan, 0, 0}, {0.5f, 0, 0}, {0, 0.5f, 0}, {inf, 0, 0}, {0.2f, 0.2f, 0}, {0.2f, 0.2f, 0}};
  g.colours.assign(g.positions.size(), {1.0f / 255.0f, 0, 0, 0});
  g.triangles = {{0, 1, 2}, {3, 1, 2}, {4, 5, 4}, {1, 2, 99}};  // NaN, inf, degenerate, index out of range
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(32, 32);
  rasterizer.draw(g.arrays(), counting_state(), fb);
  EXPECT_EQ(rasterizer.last_draw().triangles_set_up, 0u);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) ASSERT_EQ(red(fb, x, y), 0);
}

// A floor reaching behind the camera: the near plane must cut it, not let it wrap around through w < 0.
TEST(Clipping, FloorCrossingTheNearPlaneStaysBelowTheHorizon) {
  const int w = 64, h = 64;
  Geometry g;
  g.positions = {{-50, -1, 50}, {50, -1, 50}, {50, -1, -50}, {-50, -1, -50}};
  g.colours.assign(4, {1.0f / 255.0f, 0, 0, 0});
  g.triangles = {{0, 1, 2}, {0, 2, 3}};
  DrawState s = counting_state();
  ViewSpec view;
  view.eye = {0, 0, 0};
  view.target = {0, 0, -1};
  view.fov_y_degrees = 90;
  view.near = 0.1f;
  view.far = 100.0f;
  s.model_view = model_view_matrix(view);
  s.projection = projection_matrix(view, w, h);
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h);
  rasterizer.draw(g.arrays(), s, fb);
  for (int x = 0; x < w; ++x) {
    EXPECT_EQ(red(fb, x, 0), 1) << "bottom row, x = " << x;   // the floor right below the camera
    EXPECT_EQ(red(fb, x, h - 1), 0) << "top row, x = " << x;  // the sky
    EXPECT_EQ(red(fb, x, h / 2 + 1), 0) << "above the horizon";
  }
}

// Colour on a receding quad is linear in the world, not on the screen.
TEST(Interpolation, IsPerspectiveCorrect) {
  const int w = 64, h = 64;
  Geometry g;
  g.positions = {{-1, -1, -1}, {1, -1, -1}, {1, -1, -9}, {-1, -1, -9}};
  g.colours = {{0, 0, 0, 1}, {0, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}};
  g.triangles = {{0, 1, 2}, {0, 2, 3}};
  ViewSpec view;
  view.eye = {0, 0, 0};
  view.target = {0, 0, -1};
  view.fov_y_degrees = 90;
  view.near = 0.5f;
  view.far = 20.0f;
  DrawState s;
  s.model_view = model_view_matrix(view);
  s.projection = projection_matrix(view, w, h);
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h);
  rasterizer.draw(g.arrays(), s, fb);
  int checked = 0;
  for (int y = 0; y < h / 2; ++y) {
    // The ray through the centre of pixel (w/2, y) meets the floor y = −1 at depth z = 1 / |ndc_y|.
    float ndc_y = (static_cast<float>(y) + 0.5f) / (h / 2.0f) - 1.0f;
    float z = 1.0f / -ndc_y;
    if (z < 1.0f || z > 9.0f) continue;
    float expected = (z - 1.0f) / 8.0f;
    int got = red(fb, w / 2, y);
    EXPECT_NEAR(got, expected * 255.0f, 1.0f) << "row " << y;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

// GL_CLAMP_FRAGMENT_COLOR's default, FIXED_ONLY: ADD clamps at 1 into an 8-bit target and keeps the sum in a
// float one (the kiosk's coat highlights above the lacquer's radiance).
TEST(TextureEnvironment, AddClampsOnlyForEightBitTargets) {
  ImageRgbaF texel(1, 1, RgbaF{0.75f, 0.5f, 0.25f, 1.0f});
  const Texture t = std::move(Texture::from_image(texel, false).value());
  Geometry g;
  g.positions = {{-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}};  // the whole target
  g.triangles = {{0, 1, 2}};
  const std::vector<glm::vec2> uvs(3, glm::vec2(0.5f));
  VertexArrays arrays = g.arrays();
  arrays.uvs = uvs;
  DrawState s;
  s.colour = {0.5f, 0.75f, 0.5f, 1.0f};
  s.units[0].texture = &t;
  s.units[0].env = TexEnv::kAdd;
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer hdr(4, 4, Framebuffer::Format::kRgbaF), ldr(4, 4);
  rasterizer.draw(arrays, s, hdr);
  rasterizer.draw(arrays, s, ldr);
  const RgbaF sum = hdr.colourf_row(1)[1];
  EXPECT_FLOAT_EQ(sum.r, 1.25f);
  EXPECT_FLOAT_EQ(sum.g, 1.25f);
  EXPECT_FLOAT_EQ(sum.b, 0.75f);
  EXPECT_EQ(ldr.colour8_row(1)[1] & 0xFFFFFFu, 0xBFFFFFu);  // 255, 255, round(0.75·255) = 191
}

TEST(VertexStage, SphereMapTexgenFollowsTheFormula) {
  DrawState s;
  Texture t = std::move(Texture::from_image(ImageRgba8(1, 1), false).value());
  s.units[0].texture = &t;
  s.units[0].texgen = TexGen::kSphereMap;
  s.normalize = true;
  std::vector<glm::vec3> positions = {{0.3f, -0.2f, -2.0f}};
  std::vector<glm::vec3> normals = {glm::normalize(glm::vec3(0.4f, 0.5f, 1.0f))};
  VertexArrays in;
  in.positions = positions;
  in.normals = normals;
  ClipVertex out;
  run_vertex_stage(VertexProgram(s), in, 0, 1, &out);
  glm::vec3 u = glm::normalize(positions[0]), n = normals[0];
  glm::vec3 r = u - 2.0f * n * glm::dot(n, u);
  float m = 2.0f * std::sqrt(r.x * r.x + r.y * r.y + (r.z + 1) * (r.z + 1));
  EXPECT_NEAR(out.tex[0].x, r.x / m + 0.5f, 1e-6f);
  EXPECT_NEAR(out.tex[0].y, r.y / m + 0.5f, 1e-6f);
}

// The makie bowl at a small size, to keep the tests quick.
MakiePassOptions small_bowl() {
  MakiePassOptions options;
  options.width = 320;
  options.height = 240;
  options.texture_size = 256;
  return options;
}

// The lit makie bowl, rendered with the given thread count.
ImageRgba8 render_bowl(unsigned threads, bool opaque_blended = false) {
  MakiePassOptions options = small_bowl();
  options.light = true;
  MakiePass scene;
  EXPECT_TRUE(prepare_makie_pass(options, scene).ok());
  if (opaque_blended) {
    // SRC_ALPHA blending of opaque fragments equals no blending, but runs the immediate path. REPLACE, so that
    // alpha is exactly 1 (an interpolated colour's alpha need not be).
    scene.state.units[1].texture = nullptr;
    scene.state.units[0].env = TexEnv::kReplace;
    scene.texture = std::move(Texture::from_image(opaque(make_demo_makie_texture(256)), true).value());
    scene.state.units[0].texture = &scene.texture;
  }
  ThreadPool pool(threads);
  Rasterizer rasterizer(pool);
  Framebuffer fb(scene.width, scene.height);
  draw_makie_pass(rasterizer, scene, fb);
  if (!opaque_blended) return fb.to_image();
  ImageRgba8 deferred = fb.to_image();
  scene.state.blend = Blend::kAlpha;
  draw_makie_pass(rasterizer, scene, fb);
  ImageRgba8 immediate = fb.to_image();
  EXPECT_TRUE(deferred.pixels().size() == immediate.pixels().size() &&
              std::equal(deferred.pixels().begin(), deferred.pixels().end(), immediate.pixels().begin()))
      << "deferred and immediate shading differ";
  return deferred;
}

TEST(Determinism, PictureIsBitIdenticalWhateverTheThreadCount) {
  ImageRgba8 one = render_bowl(1);
  for (unsigned threads : {2u, 3u, 8u}) {
    ImageRgba8 many = render_bowl(threads);
    ASSERT_EQ(one.size(), many.size());
    EXPECT_TRUE(std::equal(one.pixels().begin(), one.pixels().end(), many.pixels().begin())) << threads << " threads";
  }
}

TEST(Determinism, DeferredShadingEqualsShadingInOrder) {
  render_bowl(2, true);
}

// The coverage pass, the deferred fragment pass and the samplers give the same bits on every instruction set
// they are compiled for that this processor supports (SSSE3 to AVX-512 here, say) as on the baseline: every
// filter, lit and unlit (the float and the 8-bit pipelines), into 8-bit and float targets, and two float sphere
// maps sampled together as the kiosk's metal and coat are.
TEST(Determinism, WideVectorsGiveTheSamePicture) {
  for (Filter filter : {Filter::kNearest, Filter::kLinear, Filter::kLinearMipmapLinear}) {
    for (bool light : {false, true}) {
      for (bool float_maps : {false, true}) {
        MakiePassOptions options = small_bowl();
        options.filter = filter;
        options.light = light;
        MakiePass scene;
        ASSERT_TRUE(prepare_makie_pass(options, scene).ok());
        Texture map_f;
        if (float_maps) {
          // The sphere map as float texels, on units 1 and 2 with the same coordinates: the paired sampler.
          const Texture::Level& l = scene.spheremap.level(0);
          std::vector<RgbaF> texels;
          for (std::uint32_t p : l.texels8)
            texels.push_back({static_cast<float>(p & 255u) / 255.0f, static_cast<float>((p >> 8) & 255u) / 255.0f,
                              static_cast<float>((p >> 16) & 255u) / 255.0f, 1.0f});
          map_f = *Texture::from_texels(l.width, l.height, std::move(texels), false);
          scene.state.units[1].texture = &map_f;
          scene.state.units[2] = scene.state.units[1];
          scene.state.units[2].texture = &map_f;
          scene.state.units[2].env = TexEnv::kAdd;
        }
        for (Framebuffer::Format format : {Framebuffer::Format::kRgba8, Framebuffer::Format::kRgbaF}) {
          auto render = [&] {
            ThreadPool pool(2);
            Rasterizer rasterizer(pool);
            Framebuffer fb(scene.width, scene.height, format);
            draw_makie_pass(rasterizer, scene, fb);
            return fb.to_image_f();
          };
          allow_wide_vectors(false);
          ASSERT_EQ(simd::dispatched_target(), simd::baseline_target());
          const ImageRgbaF baseline = render();
          allow_wide_vectors(true);
          for (const std::int64_t target : simd::available_targets()) {
            simd::force_target(target);
            ASSERT_EQ(simd::dispatched_target(), target) << simd::target_name(target);
            const ImageRgbaF wide = render();
            ASSERT_EQ(wide.pixels().size(), baseline.pixels().size());
            EXPECT_TRUE(std::memcmp(wide.pixels().data(), baseline.pixels().data(), wide.pixels().size_bytes()) == 0)
                << simd::target_name(target) << ": filter " << static_cast<int>(filter) << ", light " << light
                << ", float maps " << float_maps << ", float target " << (format == Framebuffer::Format::kRgbaF);
          }
          simd::force_target(0);
        }
      }
    }
  }
}

// The unlit makie pass runs in 8-bit integers into an RGBA8 target; into a float target it takes the float
// pipeline. Both must give the same picture, for every filter.
TEST(Determinism, EightBitMakiePassEqualsTheFloatPipeline) {
  for (Filter filter : {Filter::kNearest, Filter::kLinear, Filter::kLinearMipmapLinear}) {
    MakiePassOptions options = small_bowl();
    options.filter = filter;
    MakiePass scene;
    ASSERT_TRUE(prepare_makie_pass(options, scene).ok());
    ThreadPool pool(2);
    Rasterizer rasterizer(pool);
    Framebuffer eight(scene.width, scene.height), wide(scene.width, scene.height, Framebuffer::Format::kRgbaF);
    draw_makie_pass(rasterizer, scene, eight);
    draw_makie_pass(rasterizer, scene, wide);
    ImageRgba8 a = eight.to_image(), b = wide.to_image();
    EXPECT_TRUE(std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin()))
        << "filter " << static_cast<int>(filter);
  }
}

}  // namespace
}  // namespace urushi

namespace urushi {
namespace {

// Untextured blended triangles take their own row-by-row paths (blend_gouraud, and add_gouraud_rows for the
// orthographic sphere-map meshes); their colours must be exactly those the quad pipeline computes. A non-overlapping
// jittered mesh in perspective, with random vertex colours, drawn once with blending off (deferred quads) and once
// adding onto black (rows): every pixel gets one fragment, so the two pictures must be bit-identical.
void expect_blended_rows_equal_quad_shading(bool perspective) {
  const int w = 211, h = 149, n = 23;
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> jitter(-0.25f, 0.25f), colour(0.0f, 4.0f), depth(-3.0f, -1.5f);
  Geometry g;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool border = i == 0 || j == 0 || i == n || j == n;
      const float z = depth(rng);
      g.positions.push_back({(-1.2f + 2.4f * (i + (border ? 0.0f : jitter(rng))) / n) * -z,
                             (-1.2f + 2.4f * (j + (border ? 0.0f : jitter(rng))) / n) * -z, z});
      g.colours.push_back({colour(rng), colour(rng), colour(rng), 0.0f});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const unsigned a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      g.triangles.push_back({a, b, d});
      g.triangles.push_back({a, d, c});
    }
  DrawState s;
  if (perspective)
    s.projection = glm::perspective(glm::radians(60.0f), static_cast<float>(w) / h, 0.5f, 10.0f);
  else
    for (glm::vec3& p : g.positions) p = glm::vec3(p.x / -p.z, p.y / -p.z, 0.0f);  // 1/w ≡ 1: the sphere maps' rows
  s.clamp_vertex_colour = false;
  ThreadPool pool(2);
  Rasterizer rasterizer(pool);
  Framebuffer quads(w, h, Framebuffer::Format::kRgbaF), rows(w, h, Framebuffer::Format::kRgbaF);
  rasterizer.clear(quads, RgbaF{0, 0, 0, 0});
  rasterizer.draw(g.arrays(), s, quads);
  s.blend = Blend::kAdditive;
  const Rasterizer::ClearValues black{RgbaF{0, 0, 0, 0}, 1.0f};
  rasterizer.draw(g.arrays(), s, rows, &black);  // the fused clear, too
  int differ = 0, lit = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const RgbaF a = quads.colourf_row(y)[x], b = rows.colourf_row(y)[x];
      lit += a.r + a.g + a.b > 0.0f;
      differ += !(a == b);
    }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(lit, w * h / 2);  // the mesh really covers the picture
}

TEST(Interpolation, BlendedRowsEqualQuadShading) {
  expect_blended_rows_equal_quad_shading(true);
}
TEST(Interpolation, OrthographicAdditiveRowsEqualQuadShading) {
  expect_blended_rows_equal_quad_shading(false);
}

}  // namespace
}  // namespace urushi

namespace urushi {
namespace {

// Rasterizer::draw of several arrays is one draw of their concatenation: overlapping triangles with random
// colours added in float (so that a different order would round differently), in batches of different sizes —
// one empty, one longer than a setup chunk, one with an index out of its own range, which is dropped as the
// concatenation drops it — at one and two threads, and handed to the threads in another order.
TEST(Batches, DrawLikeTheirConcatenation) {
  const int w = 173, h = 131;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coordinate(-1.1f, 1.1f), step(-0.2f, 0.2f), colour(0.0f, 3.0f);
  const std::size_t sizes[] = {40, 0, 1500, 300, 7};
  std::vector<Geometry> batches;
  Geometry all;
  for (const std::size_t count : sizes) {
    Geometry g;
    for (std::size_t t = 0; t < count; ++t) {
      const glm::vec3 corner(coordinate(rng), coordinate(rng), 0.0f);
      for (int k = 0; k < 3; ++k) {
        g.positions.push_back(corner + glm::vec3(step(rng), step(rng), 0.0f));
        g.colours.push_back({colour(rng), colour(rng), colour(rng), 0.0f});
      }
      const auto v = static_cast<unsigned>(3 * t);
      g.triangles.push_back({v, v + 1, v + 2});
    }
    if (count == 300) g.triangles[17].y = static_cast<unsigned>(g.positions.size());  // out of range here
    const auto base = static_cast<unsigned>(all.positions.size());
    all.positions.insert(all.positions.end(), g.positions.begin(), g.positions.end());
    all.colours.insert(all.colours.end(), g.colours.begin(), g.colours.end());
    for (const glm::uvec3& t : g.triangles)
      all.triangles.push_back(t.y >= g.positions.size() ? glm::uvec3(0xFFFFFFFFu) : t + glm::uvec3(base));
    batches.push_back(std::move(g));
  }
  DrawState s;
  s.clamp_vertex_colour = false;
  s.blend = Blend::kAdditive;
  const Rasterizer::ClearValues black{RgbaF{0, 0, 0, 0}, 1.0f};
  for (const unsigned threads : {1u, 2u}) {
    ThreadPool pool(threads);
    Rasterizer rasterizer(pool);
    Framebuffer one(w, h, Framebuffer::Format::kRgbaF), batched(w, h, Framebuffer::Format::kRgbaF);
    rasterizer.draw(all.arrays(), s, one, &black);
    const Rasterizer::Statistics whole = rasterizer.last_draw();
    std::vector<VertexArrays> arrays;
    for (const Geometry& g : batches) arrays.push_back(g.arrays());
    rasterizer.draw(std::span<const VertexArrays>(arrays), s, batched, &black);
    EXPECT_EQ(rasterizer.last_draw().triangles_in, whole.triangles_in);
    EXPECT_EQ(rasterizer.last_draw().triangles_set_up, whole.triangles_set_up);
    EXPECT_EQ(rasterizer.last_draw().fragments_shaded, whole.fragments_shaded);
    EXPECT_GT(whole.fragments_shaded, static_cast<std::size_t>(w * h));  // the triangles overlap
    int differ = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) differ += std::memcmp(&one.colourf_row(y)[x], &batched.colourf_row(y)[x], 16) != 0;
    EXPECT_EQ(differ, 0) << threads << " threads";
    // Handed to the threads in another order, the batches still blend in theirs.
    const std::uint32_t placement[] = {3, 0, 4, 2, 1};
    rasterizer.draw(std::span<const VertexArrays>(arrays), s, batched, &black, placement);
    differ = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) differ += std::memcmp(&one.colourf_row(y)[x], &batched.colourf_row(y)[x], 16) != 0;
    EXPECT_EQ(differ, 0) << threads << " threads, placed";
  }
}

}  // namespace
}  // namespace urushi
