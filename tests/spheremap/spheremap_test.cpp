// The sphere map of §3.2 and its fast re-calculation of §3.3: the reference against closed forms, the fast
// path against the reference (the accuracy goal of docs/brdf.md), the fast path's meshes covering the lit part
// of the disc once, determinism, and bad lights.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/brdf/models.h"
#include "core/brdf/presets.h"
#include "core/brdf/specular_frame_table.h"
#include "core/raster/rasterizer.h"
#include "core/spheremap/fast_spheremap.h"
#include "core/spheremap/reference.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// The two fast paths: one disc mesh shared by all lights plus per-light lobe meshes (the default from two lights on),
// and one whole mesh per light (§3.3 as the paper draws it).
SphereMapMeshOptions path_options(bool shared) {
  SphereMapMeshOptions options;
  options.path = shared ? SphereMapMeshOptions::Path::kShared : SphereMapMeshOptions::Path::kPerLight;
  return options;
}

ImageRgbaF fast_map(const Brdf& brdf, const std::vector<SphereLight>& lights, int size, unsigned threads = 2,
                    bool shared = true) {
  ThreadPool pool(threads);
  FastSphereMap fast(pool, path_options(shared));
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

// The accuracy goal: RMS error ≤ 1 % of the map's peak, for both paths. Measured at 256² (RMS / largest in the
// highlights, % of peak, 1 / 3 / 10 lights), shared: gold-metallic-paint 0.15 / 0.32 / 0.62 and 1.2 / 2.1 / 2.5,
// silver 0.51 at ten lights, gold2 0.10; one mesh per light: 0.16 / 0.31 / 0.60 and 1.2 / 2.1 / 2.5.
TEST(FastSphereMap, MatchesTheReferenceWithinOnePercentOfPeak) {
  ThreadPool pool(2);
  for (const char* name : {"gold-metallic-paint", "silver-metallic-paint", "gold-metallic-paint2"}) {
    const BrdfPtr brdf = *make_preset(name);
    for (int count : {1, 3, 10}) {
      const auto lights = spread_lights(count);
      const ImageRgbaF reference = render_reference_sphere_map(*brdf, lights, 256, pool);
      for (bool shared : {true, false}) {
        const SphereMapError e = compare_sphere_maps(reference, fast_map(*brdf, lights, 256, 2, shared));
        EXPECT_LT(e.rms, 0.01) << name << ", " << count << " lights, shared " << shared;
        EXPECT_LT(e.max_in_highlight, shared ? 0.04 : 0.1) << name << ", " << count << " lights, shared " << shared;
        EXPECT_GT(e.peak, 0.0);
      }
    }
  }
}

// The kiosk's measured finishes are specular-frame tables: the shared path's split of the radiance must hold for
// them too (their lobe is not the model lobe the lobe rings are spaced for).
TEST(FastSphereMap, SharedPathMatchesTheReferenceForATable) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  const auto table = tabulate(*gold, 500);
  ASSERT_TRUE(table.ok());
  ThreadPool pool(2);
  for (int count : {1, 10}) {
    const auto lights = spread_lights(count);
    const SphereMapError e =
        compare_sphere_maps(render_reference_sphere_map(*table, lights, 128, pool), fast_map(*table, lights, 128));
    EXPECT_LT(e.rms, 0.01) << count << " lights";
    EXPECT_LT(e.max_in_highlight, 0.04) << count << " lights";
  }
}

TEST(FastSphereMap, GrazingAndBackLightsStayClose) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  ThreadPool pool(2);
  for (glm::vec3 d : {glm::vec3(1, 0, 0), glm::vec3(0, -1, 0.02f), glm::vec3(0.5f, 0.5f, -0.6f), glm::vec3(0, 0, 1),
                      glm::vec3(-0.3f, 0.2f, -0.3f)}) {
    SphereLight light;
    light.direction = d;
    const ImageRgbaF reference = render_reference_sphere_map(*gold, {&light, 1}, 128, pool);
    for (bool shared : {true, false}) {
      const SphereMapError e = compare_sphere_maps(reference, fast_map(*gold, {light}, 128, 2, shared));
      EXPECT_LT(e.rms, 0.01) << d.x << "," << d.y << "," << d.z << ", shared " << shared;
    }
  }
}

// The lobe mesh ends in a ring of zeros, so the shared path is continuous where a light's lobe mesh stops and the
// disc mesh alone takes over: across that border, neighbouring pixels of the fast map differ by what the
// reference's differ, to within a small share of the peak (measured: 0.12–0.16 %; a border ring left carrying
// just 5 % of the light's own radiance there reads 0.33 %).
TEST(FastSphereMap, NoSeamWhereALobeMeshEnds) {
  ThreadPool pool(2);
  const int size = 256;
  for (const char* name : {"gold-metallic-paint", "silver-metallic-paint"}) {
    const BrdfPtr brdf = *make_preset(name);
    const float cap = SphereMapMeshOptions{}.lobe_extent * lobe_width(*brdf);
    for (glm::vec3 d : {glm::vec3(0.2f, 0.3f, 0.9f), glm::vec3(-0.8f, 0.1f, 0.4f)}) {
      SphereLight light;
      light.direction = d;
      const glm::vec3 l = glm::normalize(d);
      const ImageRgbaF reference = render_reference_sphere_map(*brdf, {&light, 1}, size, pool);
      const ImageRgbaF fast = fast_map(*brdf, {light}, size);
      const double peak = peak_luminance(reference);
      auto theta = [&](int x, int y) {
        const glm::vec2 p = disc_position(x, y, size);
        const glm::vec3 n(p, std::sqrt(std::max(0.0f, 1.0f - glm::dot(p, p))));
        return std::acos(std::clamp(glm::dot(2.0f * n.z * n - glm::vec3(0, 0, 1), l), -1.0f, 1.0f));
      };
      int pairs = 0;
      double worst = 0.0;
      for (int y = 0; y + 1 < size; ++y)
        for (int x = 0; x + 1 < size; ++x) {
          if (glm::length(disc_position(x + 1, y + 1, size)) >= 0.97f ||
              glm::length(disc_position(x, y, size)) >= 0.97f)
            continue;
          const float t = theta(x, y);
          for (glm::ivec2 o : {glm::ivec2(1, 0), glm::ivec2(0, 1)}) {
            const float u = theta(x + o.x, y + o.y);
            if ((t < cap) == (u < cap)) continue;  // the pair does not straddle the lobe mesh's border
            ++pairs;
            const double jump_fast = luminance(fast.at(x + o.x, y + o.y)) - luminance(fast.at(x, y));
            const double jump_reference = luminance(reference.at(x + o.x, y + o.y)) - luminance(reference.at(x, y));
            worst = std::max(worst, std::abs(jump_fast - jump_reference) / peak);
          }
        }
      EXPECT_GT(pairs, 100) << name;
      EXPECT_LT(worst, 0.0025) << name << ", light " << d.x << "," << d.y << "," << d.z;
    }
  }
}

// The disc mesh must cover the disc exactly once: drawn with radiance 1 at every vertex, every pixel reads 1.
TEST(FastSphereMap, DiscMeshCoversTheDiscOnce) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  ThreadPool pool(2);
  for (int size : {64, 256, 512}) {
    FastSphereMap fast(pool);
    Framebuffer target(size, size, Framebuffer::Format::kRgbaF);
    fast.render(*gold, spread_lights(3), target);
    ASSERT_EQ(fast.meshes().size(), 4u);  // the disc mesh, then one lobe mesh per light
    const LightMesh& disc = fast.meshes()[0];
    std::vector<glm::vec3> positions;
    std::vector<glm::vec4> ones;
    for (const glm::vec2& p : disc.positions) {
      positions.emplace_back(p, 0.0f);
      ones.emplace_back(1, 1, 1, 0);
    }
    VertexArrays arrays;
    arrays.positions = positions;
    arrays.colours = ones;
    arrays.triangles = disc.triangles;
    DrawState state;
    state.blend = Blend::kAdditive;
    state.clamp_vertex_colour = false;
    Framebuffer fb(size, size, Framebuffer::Format::kRgbaF);
    const Rasterizer::ClearValues black{RgbaF{0, 0, 0, 1}, 1.0f};
    Rasterizer(pool).draw(arrays, state, fb, &black);
    int wrong = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        if (glm::length(disc_position(x, y, size)) < 1.0f && std::abs(fb.colourf_row(y)[x].r - 1.0f) > 1e-4f) ++wrong;
    EXPECT_EQ(wrong, 0) << size;
  }
}

// kAuto shares from two lights on, but only for a lobe whose tail the disc mesh can carry: GGX's long tail (the
// urushi coat, roughness 0.06: 4.6 % of its height still at three lobe widths) keeps one mesh per light; so does
// a single light.
TEST(FastSphereMap, AutoSharesOnlyWhereItPays) {
  CookTorrance::Params p;
  p.kd = Rgb(0.0f);
  p.ks = Rgb(1.0f);
  p.roughness = 0.06f;
  p.distribution = CookTorrance::Distribution::kGgx;
  p.shadowing = CookTorrance::Shadowing::kSmith;
  const CookTorrance coat(p, "coat");
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  ThreadPool pool(2);
  auto meshes = [&](const Brdf& brdf, int lights) {
    FastSphereMap fast(pool);
    Framebuffer target(64, 64, Framebuffer::Format::kRgbaF);
    fast.render(brdf, spread_lights(lights), target);
    return fast.meshes().size();
  };
  EXPECT_EQ(meshes(*gold, 3), 4u);  // the disc mesh and three lobe meshes
  EXPECT_EQ(meshes(*gold, 1), 1u);
  EXPECT_EQ(meshes(coat, 3), 3u);
}

TEST(FastSphereMap, LightBehindTheSphereLightsNothing) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  SphereLight light;
  light.direction = {0, 0, -1};
  EXPECT_TRUE(build_light_mesh(*gold, light, 0.3f, 128).triangles.empty());
  for (bool shared : {true, false}) {
    const ImageRgbaF map = fast_map(*gold, {light}, 64, 2, shared);
    for (const RgbaF& p : map.pixels()) EXPECT_EQ(p.r + p.g + p.b, 0.0f);
  }
}

TEST(FastSphereMap, BitIdenticalWhateverTheThreadCount) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  // Five lights on three threads: a light's mesh per work item; one or two: their vertices shaded across the pool.
  for (int count : {5, 1, 2}) {
    const auto lights = spread_lights(count);
    for (bool shared : {true, false}) {
      const ImageRgbaF a = fast_map(*gold, lights, 128, 1, shared), b = fast_map(*gold, lights, 128, 3, shared);
      EXPECT_TRUE(std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin()))
          << count << " lights, shared " << shared;
    }
  }
}

// With fewer lights than threads each mesh is built first and its vertices shaded across the pool afterwards:
// the meshes are build_light_mesh's, vertex for vertex.
TEST(FastSphereMap, MeshesShadedAcrossThePoolAreTheLightsOwn) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  const auto lights = spread_lights(2);
  ThreadPool pool(3);
  FastSphereMap maker(pool, path_options(false));
  Framebuffer target(128, 128, Framebuffer::Format::kRgbaF);
  maker.render(*gold, lights, target);
  ASSERT_EQ(maker.meshes().size(), 2u);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const LightMesh own = build_light_mesh(*gold, lights[i], lobe_width(*gold), 128, path_options(false));
    const LightMesh& made = maker.meshes()[i];
    ASSERT_EQ(made.positions.size(), own.positions.size());
    ASSERT_FALSE(own.positions.empty());
    EXPECT_TRUE(std::equal(made.positions.begin(), made.positions.end(), own.positions.begin()));
    EXPECT_TRUE(std::equal(made.radiance.begin(), made.radiance.end(), own.radiance.begin())) << "light " << i;
    EXPECT_TRUE(std::equal(made.triangles.begin(), made.triangles.end(), own.triangles.begin()));
  }
}

// The kiosk's texture of a map, made straight from the framebuffer on the pool, holds the texels of image()'s
// picture as Texture::from_image lays them out, each RGB scaled by the tint: rim extension included.
TEST(FastSphereMap, TextureIsTheImageAsATexture) {
  const BrdfPtr gold = *make_preset("gold-metallic-paint");
  const auto lights = spread_lights(4);
  ThreadPool pool(2);
  FastSphereMap maker(pool);
  Framebuffer target(96, 96, Framebuffer::Format::kRgbaF);
  maker.render(*gold, lights, target);
  const Rgb tint(0.9f, 0.75f, 0.5f);
  ImageRgbaF picture = FastSphereMap::image(target);
  for (RgbaF& p : picture.pixels()) p = {p.r * tint.r, p.g * tint.g, p.b * tint.b, p.a};
  const Texture expected = *Texture::from_image(picture, false);
  const Texture made = FastSphereMap::texture(target, pool, tint);
  ASSERT_EQ(made.width(), 96);
  ASSERT_EQ(made.height(), 96);
  const auto& a = made.level(0).texelsf;
  const auto& b = expected.level(0).texelsf;
  ASSERT_EQ(a.size(), b.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    differ += a[i].r != b[i].r || a[i].g != b[i].g || a[i].b != b[i].b || a[i].a != b[i].a;
  EXPECT_EQ(differ, 0);
  EXPECT_GT(b[0].r, 0.0f) << "the corner texel should hold the extended rim";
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
    if (z > -0.3f)
      EXPECT_EQ(doubled, 0) << "light " << i;
    else
      EXPECT_LE(doubled, lit / 25 + 1) << "light " << i;  // measured: up to 2.7 % (light 38)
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
