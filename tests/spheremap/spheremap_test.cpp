// The sphere map of §3.2 and its fast re-calculation of §3.3: the reference against closed forms, the fast
// path against the reference (the accuracy goal of docs/brdf.md), the fast path's meshes covering the lit part
// of the disc once, determinism, and bad lights.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/brdf/models.h"
#include "core/brdf/presets.h"
#include "core/raster/rasterizer.h"
#include "core/spheremap/fast_spheremap.h"
#include "core/spheremap/reference.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

ImageRgbaF fast_map(const Brdf& brdf, const std::vector<SphereLight>& lights, int size, unsigned threads = 2) {
  ThreadPool pool(threads);
  FastSphereMap fast(pool);
  Framebuffer target(size, size, Framebuffer::Format::kRgbaF);
  fast.render(brdf, lights, target);
  return FastSphereMap::image(target);
}

TEST(Reference, LambertSphereIsTheCosineLaw) {
  const Lambert white(Rgb(0.6f));
  SphereLight light;
  light.direction = {0.3f, -0.4f, 0.7f};
  light.intensity = 2.0f;
  light.colour = {1.0f, 0.5f, 0.25f};
  ThreadPool pool(2);
  const ImageRgbaF map = render_reference_sphere_map(white, {&light, 1}, 64, pool);
  const glm::vec3 l = glm::normalize(light.direction);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const glm::vec2 p = disc_position(x, y, 64);
      if (glm::dot(p, p) >= 1.0f) continue;
      const glm::vec3 n(p, std::sqrt(1.0f - glm::dot(p, p)));
      const float expected = 0.6f / kPi * 2.0f * std::max(0.0f, glm::dot(n, l));
      EXPECT_NEAR(map.at(x, y).r, expected, 1e-5f);
      EXPECT_NEAR(map.at(x, y).b, 0.25f * expected, 1e-5f);
    }
}

TEST(Reference, PointLightFallsOffWithDistance) {
  const Lambert white(Rgb(1.0f));
  SphereLight near, far;
  near.kind = far.kind = SphereLight::Kind::kPoint;
  near.position = {0, 0, 5};
  far.position = {0, 0, 10};
  const glm::vec3 top(0, 0, 1);
  const float a = sphere_radiance(white, {&near, 1}, top).r, b = sphere_radiance(white, {&far, 1}, top).r;
  EXPECT_NEAR(a / b, (9.0f * 9.0f) / (4.0f * 4.0f), 1e-3f);  // d = 4 and 9 from the sphere's pole
}

TEST(Reference, OutsideTheDiscRepeatsTheRim) {
  const Lambert white(Rgb(1.0f));
  SphereLight light;
  light.direction = {1, 0, 0.2f};
  ThreadPool pool(1);
  const ImageRgbaF map = render_reference_sphere_map(white, {&light, 1}, 32, pool);
  EXPECT_GT(map.at(31, 0).r, 0.0f);  // the corner copies the lit rim on the right
  EXPECT_EQ(map.at(0, 0).r, map.at(0, 31).r);
}

TEST(Reference, BitIdenticalWhateverTheThreadCount) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  ThreadPool one(1), three(3);
  const auto lights = spread_lights(3);
  EXPECT_EQ(render_reference_sphere_map(*gold, lights, 96, one).pixels().size(), 96u * 96u);
  const ImageRgbaF a = render_reference_sphere_map(*gold, lights, 96, one);
  const ImageRgbaF b = render_reference_sphere_map(*gold, lights, 96, three);
  EXPECT_TRUE(std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin()));
}

// The accuracy goal: RMS error ≤ 1 % of the map's peak (measured: 0.16 %, 0.31 % and 0.60 % for 1, 3 and 10
// lights with the default mesh).
TEST(FastSphereMap, MatchesTheReferenceWithinOnePercentOfPeak) {
  ThreadPool pool(2);
  for (const char* name : {"gold-metallic-paint", "silver-metallic-paint", "gold-metallic-paint2"}) {
    const BrdfPtr brdf = *make_preset(name);
    for (int count : {1, 3, 10}) {
      const auto lights = spread_lights(count);
      const SphereMapError e =
          compare_sphere_maps(render_reference_sphere_map(*brdf, lights, 256, pool), fast_map(*brdf, lights, 256));
      EXPECT_LT(e.rms, 0.01) << name << ", " << count << " lights";
      EXPECT_LT(e.max_in_highlight, 0.1) << name << ", " << count << " lights";
      EXPECT_GT(e.peak, 0.0);
    }
  }
}

TEST(FastSphereMap, GrazingAndBackLightsStayClose) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  ThreadPool pool(2);
  for (glm::vec3 d : {glm::vec3(1, 0, 0), glm::vec3(0, -1, 0.02f), glm::vec3(0.5f, 0.5f, -0.6f), glm::vec3(0, 0, 1)}) {
    SphereLight light;
    light.direction = d;
    const SphereMapError e = compare_sphere_maps(render_reference_sphere_map(*gold, {&light, 1}, 128, pool),
                                                 fast_map(*gold, {light}, 128));
    EXPECT_LT(e.rms, 0.01) << d.x << "," << d.y << "," << d.z;
  }
}

TEST(FastSphereMap, LightBehindTheSphereLightsNothing) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  SphereLight light;
  light.direction = {0, 0, -1};
  EXPECT_TRUE(build_light_mesh(*gold, light, 0.3f, 128).triangles.empty());
  const ImageRgbaF map = fast_map(*gold, {light}, 64);
  for (const RgbaF& p : map.pixels()) EXPECT_EQ(p.r + p.g + p.b, 0.0f);
}

TEST(FastSphereMap, BitIdenticalWhateverTheThreadCount) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  const auto lights = spread_lights(5);
  const ImageRgbaF a = fast_map(*gold, lights, 128, 1), b = fast_map(*gold, lights, 128, 3);
  EXPECT_TRUE(std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin()));
}

// Each light's mesh must cover the lit part of the disc exactly once, or additive blending would count light
// twice or drop it: with radiance 1 at every vertex, every lit pixel must read 1. Tolerated: a few pixels at the
// two corners where the terminator meets the rim (the ring there turns sharply and a chord cuts the corner),
// and, for lights well behind the sphere, a few per cent of the lit crescent doubled: the polar mesh around l
// passes close to R = −V, where the map onto the disc is singular (all of the rim), and chords there overlap.
TEST(FastSphereMap, MeshesCoverTheLitPartOfTheDiscOnce) {
  const Lambert white(Rgb(1.0f));
  ThreadPool pool(2);
  Rasterizer rasterizer(pool);
  const int size = 256;
  for (int i = 0; i < 40; ++i) {
    const float z = 1.0f - 1.9f * (i + 0.5f) / 40, r = std::sqrt(1 - z * z), a = 2.4f * i;
    SphereLight light;
    light.direction = {r * std::cos(a), r * std::sin(a), z};
    const glm::vec3 l = glm::normalize(light.direction);
    const LightMesh mesh = build_light_mesh(white, light, 0.3f, size);
    std::vector<glm::vec3> positions;
    std::vector<glm::vec4> ones;
    for (const glm::vec2& p : mesh.positions) {
      positions.emplace_back(p, 0.0f);
      ones.emplace_back(1, 1, 1, 0);
    }
    VertexArrays arrays;
    arrays.positions = positions;
    arrays.colours = ones;
    arrays.triangles = mesh.triangles;
    DrawState state;
    state.blend = Blend::kAdditive;
    state.clamp_vertex_colour = false;
    Framebuffer fb(size, size, Framebuffer::Format::kRgbaF);
    const Rasterizer::ClearValues black{RgbaF{0, 0, 0, 1}, 1.0f};
    rasterizer.draw(arrays, state, fb, &black);
    int doubled = 0, holes = 0, lit = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const float px = (x + 0.5f) / size * 2 - 1, py = (y + 0.5f) / size * 2 - 1;
        if (px * px + py * py >= 1.0f) continue;
        const glm::vec3 n(px, py, std::sqrt(1.0f - px * px - py * py));
        const float v = fb.colourf_row(y)[x].r, cosine = glm::dot(n, l);
        lit += cosine > 0.0f;
        doubled += v > 1.5f;
        if (v < 0.5f && cosine > 0.02f) {
          ++holes;
          EXPECT_LT(cosine, 0.2f) << "hole away from the terminator, light " << i << " at " << x << "," << y;
        }
      }
    EXPECT_LE(holes, 40) << "light " << i;
    if (z > -0.3f) EXPECT_EQ(doubled, 0) << "light " << i;
    else EXPECT_LE(doubled, lit / 25 + 1) << "light " << i;  // measured: up to 2.7 % (light 38)
  }
}

TEST(Lights, BadLightsAreNamed) {
  SphereLight zero;
  zero.direction = {0, 0, 0};
  SphereLight dark;
  dark.intensity = 0.0f;
  SphereLight inside;
  inside.kind = SphereLight::Kind::kPoint;
  inside.position = {0, 0, 0.5f};
  SphereLight nan;
  nan.direction = {std::nanf(""), 0, 1};
  SphereLight no_falloff;
  no_falloff.kind = SphereLight::Kind::kPoint;
  no_falloff.falloff = {0, 0, 0};
  const SphereLight good;
  for (const SphereLight& bad : {zero, dark, inside, nan, no_falloff}) {
    const Status s = validate_lights(std::vector<SphereLight>{good, bad});
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().message.rfind("light 2: ", 0), 0u) << s.error().message;
  }
  EXPECT_TRUE(validate_lights(std::vector<SphereLight>{good}).ok());
}

}  // namespace
}  // namespace urushi
