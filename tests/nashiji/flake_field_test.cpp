// The flake field against a linear scan over every flake, and the nashiji renderer against its formulas on
// scenes with a known answer.
#include "core/nashiji/flake_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/base/hash.h"
#include "core/brdf/clear_coat.h"
#include "core/nashiji/builtin_nashiji.h"
#include "core/nashiji/distribution.h"
#include "core/nashiji/nashiji_tracer.h"
#include "core/nashiji/superellipsoid.h"

namespace urushi {
namespace {

float uniform(std::uint32_t i, std::uint32_t stream) {
  return static_cast<float>(hash2(i, stream) >> 8) * 0x1p-24f;
}

std::vector<Flake> coat_flakes(glm::dvec2 size) {
  NashijiCoat coat = default_nashiji_coat();
  auto flakes = flakes_of_rectangle(coat, size);
  EXPECT_TRUE(flakes.ok());
  return flakes->flakes;
}

// The nearest flake by testing every flake: the platelet or the superellipsoid in its own frame.
bool brute_force(const std::vector<Flake>& flakes, const std::vector<FlakeShape>& shapes, bool exact,
                 const glm::vec3& o, const glm::vec3& d, float t_max, FlakeFieldHit& best) {
  bool found = false;
  for (std::size_t i = 0; i < flakes.size(); ++i) {
    const Flake& f = flakes[i];
    const glm::quat to_flake = glm::conjugate(f.orientation);
    const Superellipsoid s{f.half_axes, shapes[f.layer]};
    const Ray ray{to_flake * (o - f.centre), to_flake * d, 0.0f, found ? best.t : t_max};
    FlakeHit h;
    if ((exact ? intersect_superellipsoid(s, ray, h) : intersect_platelet(s, ray, h)) && h.t > 0.0f &&
        (!found || h.t < best.t)) {
      best = {h.t, static_cast<std::uint32_t>(i), f.orientation * h.normal};
      found = true;
    }
  }
  return found;
}

void expect_same_as_brute_force(bool exact, int rays) {
  const std::vector<Flake> flakes = coat_flakes({0.01, 0.008});
  const std::vector<FlakeShape> shapes(default_nashiji_coat().layers.size(), FlakeShape{});
  std::vector<FlakeShape> layer_shapes;
  for (const NashijiLayer& l : default_nashiji_coat().layers) layer_shapes.push_back(l.shape);
  const FlakeField field(flakes, layer_shapes, exact);
  const float top = static_cast<float>(coat_thickness_m(default_nashiji_coat()));
  int hits = 0, misses = 0;
  for (int k = 0; k < rays; ++k) {
    const std::uint32_t i = static_cast<std::uint32_t>(k);
    // From the top surface down at up to 40° off the normal (what refraction into n = 1.5 allows), and some
    // shadow-like rays from inside going up.
    const glm::vec3 o(0.001f + 0.008f * uniform(i, 1), 0.001f + 0.006f * uniform(i, 2),
                      k % 4 == 0 ? top * uniform(i, 6) : top);
    const float theta = 0.7f * uniform(i, 3), phi = 6.2832f * uniform(i, 4);
    glm::vec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
    if (k % 4 == 0) d.z = -d.z;
    const float t_max = (d.z < 0.0f ? o.z : top - o.z) / std::abs(d.z);
    FlakeFieldHit a, b;
    const bool got = field.intersect(o, d, 0.0f, t_max, a);
    const bool want = brute_force(flakes, layer_shapes, exact, o, d, t_max, b);
    ASSERT_EQ(got, want) << "ray " << k;
    ASSERT_EQ(field.occluded(o, d, 0.0f, t_max), want) << "ray " << k;
    if (!got) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_NEAR(a.t, b.t, 1e-6f * t_max + 1e-9f) << "ray " << k;
    EXPECT_EQ(a.flake, b.flake) << "ray " << k;
    EXPECT_LT(glm::dot(a.normal, d), 0.0f) << "the normal faces the ray";
  }
  EXPECT_GT(hits, rays / 10);
  EXPECT_GT(misses, rays / 20);
}

TEST(FlakeField, PlateletsMatchALinearScan) {
  expect_same_as_brute_force(false, 3000);
}
TEST(FlakeField, SuperellipsoidsMatchALinearScan) {
  expect_same_as_brute_force(true, 600);
}

TEST(FlakeField, EmptyAndOutsideMissAndMemoryIsCounted) {
  const FlakeField empty({}, {}, false);
  FlakeFieldHit hit;
  EXPECT_FALSE(empty.intersect({0, 0, 1}, {0, 0, -1}, 0.0f, 2.0f, hit));
  const std::vector<Flake> flakes = coat_flakes({0.004, 0.004});
  const FlakeField field(flakes, std::vector<FlakeShape>(3), false);
  EXPECT_FALSE(field.intersect({0.5f, 0.5f, 1e-3f}, {0, 0, -1}, 0.0f, 1e-3f, hit));  // far beside the flakes
  EXPECT_GE(field.memory_bytes(), flakes.size() * sizeof(Flake));
}

// A coat without flakes over a black-free ground: the ground's radiance is the renderer's formula, term by term.
TEST(NashijiTracer, ClearCoatOverTheGroundFollowsTheRadiometry) {
  ThreadPool pool(2);
  NashijiPanel panel;
  panel.size_m = {0.02, 0.02};
  for (NashijiLayer& l : panel.coat.layers) l.density_per_m2 = 0.0;
  panel.coat.ground_colour = {0.5f, 0.5f, 0.5f};
  TraceLight light;
  light.direction = glm::normalize(glm::vec3(0.0f, 0.6f, 0.8f));
  light.irradiance = Rgb(2.0f);
  NashijiOptions options;
  options.ambient = Rgb(0.0f);
  auto tracer = NashijiTracer::make(panel, {light}, options, pool);
  ASSERT_TRUE(tracer.ok()) << tracer.error().message;
  EXPECT_EQ((*tracer)->flake_count(), 0u);
  // Looking straight down at the middle of the panel, 0.2 m above it.
  const glm::mat4 view = glm::lookAt(glm::vec3(0.01f, 0.01f, 0.2f), glm::vec3(0.01f, 0.01f, 0.0f), glm::vec3(0, 1, 0));
  const glm::mat4 projection = glm::perspective(glm::radians(10.0f), 1.0f, 0.05f, 1.0f);
  const ImageRgbaF image = (*tracer)->render(view, projection, 33, 33, pool);
  const RgbaF c = image.at(16, 16);

  const float n = 1.5f;
  auto fresnel = [&](float cos_i) {
    const float cos_t = std::sqrt(1.0f - (1.0f - cos_i * cos_i) / (n * n));
    const float rs = (cos_i - n * cos_t) / (cos_i + n * cos_t), rp = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    return 0.5f * (rs * rs + rp * rp);
  };
  const float cos_l = 0.8f, sin_l_in = 0.6f / n, cos_l_in = std::sqrt(1.0f - sin_l_in * sin_l_in);
  const NashijiCoat& coat = panel.coat;
  auto tau = [&](int channel) {
    double t = coat.varnish.thickness_m * coat.varnish.absorption_per_m[channel];
    for (const NashijiLayer& l : coat.layers) t += l.thickness_m * l.absorption_per_m[channel];
    return static_cast<float>(t);
  };
  for (int ch = 0; ch < 3; ++ch) {
    const float ground =
        0.5f / std::numbers::pi_v<float> * 2.0f * (1.0f - fresnel(cos_l)) * cos_l / cos_l_in * cos_l_in;
    const float through = (1.0f - fresnel(1.0f)) / (n * n) * std::exp(-tau(ch) * (1.0f + 1.0f / cos_l_in));
    ClearCoat top;
    top.ior = n;
    const float gloss = make_clear_coat_brdf(top)->eval(light.direction, {0, 0, 1})[ch] * 2.0f * cos_l;
    const float got = ch == 0 ? c.r : ch == 1 ? c.g : c.b;
    EXPECT_NEAR(got, ground * through + gloss, 2e-4f * (ground * through + gloss)) << "channel " << ch;
  }
  EXPECT_GT(c.r, c.b);  // the varnish is yellowish: blue is absorbed most
}

TEST(NashijiTracer, FlakesShadowTheGroundAndSparkleOnlyNearTheirMirrorDirection) {
  ThreadPool pool(2);
  NashijiPanel panel;
  panel.size_m = {0.02, 0.02};
  for (NashijiLayer& l : panel.coat.layers) l.density_per_m2 = 0.0;
  panel.coat.ground_colour = {0.5f, 0.5f, 0.5f};
  // One flat flake 0.5 mm wide, 0.3 mm above the ground at the middle: the light straight above puts its
  // shadow right under it, and the camera straight above sees the flake's mirror image of the light.
  Flake flake;
  flake.centre = {0.01f, 0.01f, 0.3e-3f};
  flake.half_axes = {0.25e-3f, 0.25e-3f, 5e-6f};
  TraceLight above;
  above.direction = {0.0f, 0.0f, 1.0f};
  above.irradiance = Rgb(1.0f);
  NashijiOptions options;
  options.ambient = Rgb(0.0f);
  auto tracer = NashijiTracer::make_with_flakes(panel, {flake}, {above}, options);
  ASSERT_TRUE(tracer.ok());
  const glm::mat4 view = glm::lookAt(glm::vec3(0.01f, 0.01f, 0.2f), glm::vec3(0.01f, 0.01f, 0.0f), glm::vec3(0, 1, 0));
  const glm::mat4 projection = glm::perspective(glm::radians(2.0f), 1.0f, 0.05f, 1.0f);  // 7 mm across
  const ImageRgbaF on = (*tracer)->render(view, projection, 65, 65, pool);
  // The centre is the flake: a gold mirror of the light, several times brighter than the grey ground beside it,
  // which itself carries the varnish's own reflection of the light (≈ 0.9 here).
  EXPECT_GT(on.at(32, 32).r, 4.0f * on.at(2, 32).r);
  EXPECT_GT(on.at(32, 32).r, on.at(32, 32).b);  // gold
  // Seen from 40° off, the same flake does not send the light to the eye: the flake is darker than the ground
  // around, and the ground's own shadow of it shows where the eye looks past the flake.
  const glm::mat4 oblique = glm::lookAt(glm::vec3(0.01f, 0.01f - 0.2f * std::sin(0.7f), 0.2f * std::cos(0.7f)),
                                        glm::vec3(0.01f, 0.01f, 0.0f), glm::vec3(0, 0, 1));
  const ImageRgbaF off = (*tracer)->render(oblique, projection, 65, 65, pool);
  float darkest = 1e9f, brightest = 0.0f;
  for (int y = 0; y < 65; ++y)
    for (int x = 0; x < 65; ++x) {
      darkest = std::min(darkest, off.at(x, y).r);
      brightest = std::max(brightest, off.at(x, y).r);
    }
  EXPECT_LT(darkest, 0.2f * off.at(2, 2).r);    // the flake or its shadow
  EXPECT_LT(brightest, 2.0f * off.at(2, 2).r);  // no sparkle
}

TEST(NashijiTracer, TheSamePictureAtAnyThreadCountAndErrorsBeforeRendering) {
  NashijiPanel panel;
  panel.size_m = {0.01, 0.01};
  TraceLight light;
  light.direction = glm::normalize(glm::vec3(0.2f, 0.3f, 1.0f));
  ThreadPool one(1), three(3);
  NashijiOptions options;
  options.spp = 4;
  auto a = NashijiTracer::make(panel, {light}, options, one);
  auto b = NashijiTracer::make(panel, {light}, options, three);
  ASSERT_TRUE(a.ok() && b.ok());
  const glm::mat4 view =
      glm::lookAt(glm::vec3(0.005f, -0.05f, 0.08f), glm::vec3(0.005f, 0.005f, 0.0f), glm::vec3(0, 0, 1));
  const glm::mat4 projection = glm::perspective(glm::radians(12.0f), 1.5f, 0.01f, 1.0f);
  const ImageRgbaF x = (*a)->render(view, projection, 48, 32, one), y = (*b)->render(view, projection, 48, 32, three);
  for (std::size_t i = 0; i < x.pixels().size(); ++i) ASSERT_EQ(x.pixels()[i], y.pixels()[i]) << "pixel " << i;

  auto dark = NashijiTracer::make(panel, {}, options, one);
  ASSERT_FALSE(dark.ok());
  EXPECT_EQ(dark.error().message, "nashiji: the scene has no lights (nothing would sparkle)");
  panel.coat.layers[1].density_per_m2 = -1.0;
  auto negative = NashijiTracer::make(panel, {light}, options, one);
  ASSERT_FALSE(negative.ok());
  EXPECT_NE(negative.error().message.find("layers[1].density_per_m2"), std::string::npos) << negative.error().message;
  EXPECT_EQ(negative.error().message.find('\n'), std::string::npos);
}

// The flat panel's rays shaded four at a time give the bits of one at a time: the built-in lid (its motif and
// its metal, a directional key and a point lamp), from its home and from a raking angle, one sample a pixel and
// three (packets then straddle pixels), and a width that leaves partial packets at the ends of rows.
TEST(NashijiTracer, RayPacketsGiveTheBitsOfOneRayAtATime) {
  ThreadPool pool(2);
  const NashijiScene lid = builtin_nashiji_scene();
  constexpr int kW = 98, kH = 72;
  const glm::mat4 projection = glm::perspective(glm::radians(lid.fov_deg), float(kW) / kH, 0.01f, 2.0f);
  for (int spp : {1, 3}) {
    NashijiOptions one_by_one;
    one_by_one.spp = spp;
    one_by_one.ray_packets = false;
    NashijiOptions packets = one_by_one;
    packets.ray_packets = true;
    auto a = make_nashiji_tracer(lid, one_by_one, pool), b = make_nashiji_tracer(lid, packets, pool);
    ASSERT_TRUE(a.ok() && b.ok());
    for (const auto& [yaw, pitch] : {std::pair{0.0f, lid.pitch_deg}, std::pair{50.0f, 25.0f}}) {
      const glm::mat4 view = nashiji_view(lid, yaw, pitch, lid.distance);
      const ImageRgbaF x = (*a)->render(view, projection, kW, kH, pool),
                       y = (*b)->render(view, projection, kW, kH, pool);
      int lit = 0;
      for (std::size_t i = 0; i < x.pixels().size(); ++i) {
        ASSERT_EQ(x.pixels()[i], y.pixels()[i]) << "pixel " << i << ", spp " << spp << ", yaw " << yaw;
        lit += x.pixels()[i].a > 0.0f;
      }
      EXPECT_GT(lit, kW * kH / 10) << "the lid fills part of the picture";
    }
  }
}

}  // namespace
}  // namespace urushi
