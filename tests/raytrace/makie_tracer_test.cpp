// The makie tracer's shading against the formula of makie_tracer.h, term by term, on scenes where the answer is
// known in closed form: a lacquered square seen head-on under one light.
#include "core/raytrace/makie_tracer.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "core/brdf/models.h"
#include "core/geometry/shapes.h"

namespace urushi {
namespace {

constexpr int kSize = 33;  // odd: the centre pixel's ray is the camera's axis exactly

struct Stage {
  Mesh floor = make_quad(2.0f, 2.0f);  // z = 0, normal +z
  Texture texture;
  glm::mat4 view = glm::lookAt(glm::vec3(0, 0, 2), glm::vec3(0), glm::vec3(0, 1, 0));
  glm::mat4 projection = glm::perspective(glm::radians(30.0f), 1.0f, 0.1f, 10.0f);

  explicit Stage(Rgba8 texel = {128, 64, 32, 0}) {
    texture = *Texture::from_image(ImageRgba8(4, 4, texel), false, "test");
  }
  MakieScene scene(const Brdf* metal = nullptr) const {
    MakieScene s;
    s.pieces.push_back({&floor, glm::mat4(1.0f), &texture, metal});
    s.coat.strength = 0.0f;
    s.ambient = Rgb(0.0f);
    s.background = {0, 0, 0, 1};
    TraceLight light;
    light.direction = {0.0f, 0.6f, 0.8f};
    light.irradiance = Rgb(2.0f);
    s.lights.push_back(light);
    return s;
  }
};

RgbaF centre(const MakieTracer& tracer, const Stage& stage, const TraceOptions& options, ThreadPool& pool) {
  const ImageRgbaF image = tracer.render(stage.view, stage.projection, kSize, kSize, options, pool);
  return image.at(kSize / 2, kSize / 2);
}

TraceOptions one_sample() {
  TraceOptions o;
  o.spp = 1;
  return o;
}

TEST(MakieTracer, UrushiIsLambertTimesTheIrradiance) {
  ThreadPool pool(2);
  Stage stage;
  auto tracer = MakieTracer::make(stage.scene(), pool);
  ASSERT_TRUE(tracer.ok()) << tracer.error().message;
  TraceOptions o = one_sample();
  o.coat_transmission = false;
  const RgbaF c = centre(**tracer, stage, o, pool);
  const float e_cos = 2.0f * 0.8f / std::numbers::pi_v<float>;
  EXPECT_NEAR(c.r, 128 / 255.0f * e_cos, 1e-5f);
  EXPECT_NEAR(c.g, 64 / 255.0f * e_cos, 1e-5f);
  EXPECT_NEAR(c.b, 32 / 255.0f * e_cos, 1e-5f);
  EXPECT_EQ(c.a, 1.0f);  // covered

  // Through the coat the light loses 1 − F on the way in (at θi) and on the way out (head-on).
  o.coat_transmission = true;
  const RgbaF t = centre(**tracer, stage, o, pool);
  EXPECT_NEAR(t.r / c.r, coat_transmittance(1.5f, 0.8f) * coat_transmittance(1.5f, 1.0f), 1e-5f);
  EXPECT_NEAR(coat_transmittance(1.5f, 1.0f), 0.96f, 1e-6f);
}

TEST(MakieTracer, FullMetalCoverageIsTheMetalsBrdfUnderTheTint) {
  ThreadPool pool(2);
  Stage stage(Rgba8{0, 0, 0, 255});
  CookTorrance::Params p;
  p.ks = Rgb(0.9f, 0.7f, 0.3f);
  p.roughness = 0.3f;
  const CookTorrance metal(p);
  MakieScene scene = stage.scene(&metal);
  scene.coat.tint = Rgb(1.0f, 0.9f, 0.8f);
  auto tracer = MakieTracer::make(scene, pool);
  ASSERT_TRUE(tracer.ok());
  const RgbaF c = centre(**tracer, stage, one_sample(), pool);
  // Seen head-on, the light 36.87° off the normal: any tangent frame gives the same isotropic f.
  const Rgb f = metal.eval({0.0f, 0.6f, 0.8f}, {0.0f, 0.0f, 1.0f}) * scene.coat.tint * 2.0f * 0.8f;
  EXPECT_NEAR(c.r, f.r, 1e-5f * f.r + 1e-7f);
  EXPECT_NEAR(c.g, f.g, 1e-5f * f.g + 1e-7f);
  EXPECT_NEAR(c.b, f.b, 1e-5f * f.b + 1e-7f);
}

TEST(MakieTracer, TheCoatAddsItsGlossyReflectionOnTop) {
  ThreadPool pool(2);
  Stage stage;
  MakieScene scene = stage.scene();
  scene.coat.strength = 1.0f;
  auto with_coat = MakieTracer::make(scene, pool);
  scene.coat.strength = 0.0f;
  auto without = MakieTracer::make(scene, pool);
  ASSERT_TRUE(with_coat.ok() && without.ok());
  const RgbaF a = centre(**with_coat, stage, one_sample(), pool), b = centre(**without, stage, one_sample(), pool);
  const Rgb coat = make_clear_coat_brdf(ClearCoat{})->eval({0.0f, 0.6f, 0.8f}, {0.0f, 0.0f, 1.0f}) * 2.0f * 0.8f;
  EXPECT_NEAR(a.r - b.r, coat.r, 1e-5f);
  EXPECT_NEAR(a.b - b.b, coat.b, 1e-5f);
}

TEST(MakieTracer, ShadowRaysDarkenWhatAnOccluderHides) {
  ThreadPool pool(2);
  Stage stage;
  // A card 0.3 above the floor on the light's side: its shadow falls on the floor's centre, which the camera
  // still sees past the card's edge.
  const Mesh card = make_quad(0.3f, 0.3f);
  MakieScene scene = stage.scene();
  scene.lights[0].direction = {0.6f, 0.0f, 0.8f};
  scene.pieces.push_back(
      {&card, glm::translate(glm::mat4(1.0f), {0.225f + 0.01f, 0.0f, 0.3f}), &stage.texture, nullptr});
  auto tracer = MakieTracer::make(scene, pool);
  ASSERT_TRUE(tracer.ok());
  TraceOptions o = one_sample();
  const ImageRgbaF shadowed = (*tracer)->render(stage.view, stage.projection, kSize, kSize, o, pool);
  o.shadows = false;
  const ImageRgbaF lit = (*tracer)->render(stage.view, stage.projection, kSize, kSize, o, pool);
  const int c = kSize / 2;
  EXPECT_EQ(shadowed.at(c, c).r, 0.0f);
  EXPECT_GT(lit.at(c, c).r, 0.1f);
  // Away from the shadow (left of the centre, the card is to the right) the two agree exactly.
  EXPECT_EQ(shadowed.at(c - 8, c).r, lit.at(c - 8, c).r);
  EXPECT_GT(shadowed.at(c - 8, c).r, 0.1f);
}

TEST(MakieTracer, PointLightsFallOffWithTheirTrueDistanceUnlessMadeDistant) {
  ThreadPool pool(2);
  Stage stage;
  MakieScene scene = stage.scene();
  scene.lights[0].kind = TraceLight::Kind::kPoint;
  scene.lights[0].position = {0.0f, 0.0f, 1.0f};
  scene.lights[0].falloff = {0.5f, 0.0f, 1.0f};
  scene.light_origin = {0.0f, 0.0f, -1.0f};
  auto tracer = MakieTracer::make(scene, pool);
  ASSERT_TRUE(tracer.ok());
  TraceOptions o = one_sample();
  o.coat_transmission = false;
  const float rho = 128 / 255.0f / std::numbers::pi_v<float>;
  EXPECT_NEAR(centre(**tracer, stage, o, pool).r, rho * 2.0f / 1.5f, 1e-5f);  // d = 1, straight above
  o.distant_lights = true;
  EXPECT_NEAR(centre(**tracer, stage, o, pool).r, rho * 2.0f / 4.5f, 1e-5f);  // d = 2 from the origin given
}

TEST(MakieTracer, SphereMapShadingIsExactWhereTheViewIsTheCameraAxis) {
  ThreadPool pool(2);
  Stage stage(Rgba8{0, 0, 0, 255});
  CookTorrance::Params p;
  p.roughness = 0.2f;
  const CookTorrance metal(p);
  auto tracer = MakieTracer::make(stage.scene(&metal), pool);
  ASSERT_TRUE(tracer.ok());
  TraceOptions exact = one_sample(), map = one_sample();
  map.sphere_map_shading = true;
  const ImageRgbaF a = (*tracer)->render(stage.view, stage.projection, kSize, kSize, exact, pool);
  const ImageRgbaF b = (*tracer)->render(stage.view, stage.projection, kSize, kSize, map, pool);
  const int c = kSize / 2;
  EXPECT_NEAR(a.at(c, c).g, b.at(c, c).g, 1e-6f);
  // Off the axis the distant-viewer assumption moves the highlight: the pictures must differ somewhere.
  double largest = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) largest = std::max(largest, double(std::abs(a.at(x, y).g - b.at(x, y).g)));
  EXPECT_GT(largest, 1e-3);
}

TEST(MakieTracer, TheSamePictureAtAnyThreadCount) {
  Stage stage(Rgba8{200, 120, 40, 128});
  const CookTorrance metal{CookTorrance::Params{}};
  ThreadPool one(1), three(3);
  auto a = MakieTracer::make(stage.scene(&metal), one);
  auto b = MakieTracer::make(stage.scene(&metal), three);
  ASSERT_TRUE(a.ok() && b.ok());
  TraceOptions o;
  o.spp = 5;  // N-rooks
  const ImageRgbaF x = (*a)->render(stage.view, stage.projection, 40, 24, o, one);
  const ImageRgbaF y = (*b)->render(stage.view, stage.projection, 40, 24, o, three);
  ASSERT_EQ(x.pixels().size(), y.pixels().size());
  for (std::size_t i = 0; i < x.pixels().size(); ++i) ASSERT_EQ(x.pixels()[i], y.pixels()[i]) << "pixel " << i;
}

TEST(MakieTracer, AScenesWithoutLightsOrPiecesIsRefusedInOneLine) {
  ThreadPool pool(1);
  Stage stage;
  MakieScene dark = stage.scene();
  dark.lights.clear();
  auto a = MakieTracer::make(dark, pool);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().message, "ray tracer: the scene has no lights (nothing would be seen)");
  MakieScene empty = stage.scene();
  empty.pieces.clear();
  EXPECT_FALSE(MakieTracer::make(empty, pool).ok());
  MakieScene bad = stage.scene();
  bad.lights[0].direction = glm::vec3(0.0f);
  auto c = MakieTracer::make(bad, pool);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().message, "ray tracer: light 1: zero or non-finite direction");
}

}  // namespace
}  // namespace urushi
