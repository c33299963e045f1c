// The kiosk's frame (core/render): the tone mapper's table against the curve it tabulates, and the exhibit
// renderer's physics — the urushi's Lambertian radiance through the residual texture and Gouraud lighting, the
// metal's through the sphere map, the coat's highlight — on a sphere whose answer is known.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>

#include "core/brdf/models.h"
#include "core/geometry/shapes.h"
#include "core/image/colour.h"
#include "core/raster/camera.h"
#include "core/render/exhibit_renderer.h"
#include "core/render/tone_map.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

TEST(ToneMap, TableFollowsTheCurveWithinRounding) {
  for (ToneCurve curve : {ToneCurve::kClamp, ToneCurve::kReinhard, ToneCurve::kAces}) {
    const ToneMapper tone(0.5f, curve);
    for (double x = 1e-5; x < 1e3; x *= 1.0007) {
      const double exact = 255.0 * linear_to_srgb(static_cast<float>(apply_tone_curve(curve, std::exp2(0.5) * x)));
      EXPECT_NEAR(tone.code(static_cast<float>(x)), exact, 0.5 + 0.15) << tone_curve_name(curve) << " x = " << x;
    }
    EXPECT_EQ(tone.code(0.0f), 0);
    EXPECT_EQ(tone.code(-1.0f), 0);
    EXPECT_EQ(tone.code(std::nanf("")), 0);
    EXPECT_EQ(tone.code(std::numeric_limits<float>::infinity()), 255);
  }
}

TEST(ToneMap, OneStopOfExposureIsExactlyADoubledInput) {
  // Keys of x and 2x differ by one in the exponent, and the table is evaluated at interval centres, which
  // double exactly: the codes must be identical, not just close.
  const ToneMapper base(0.0f, ToneCurve::kAces), brighter(1.0f, ToneCurve::kAces);
  for (float x = 1e-4f; x < 100.0f; x *= 1.01f) EXPECT_EQ(brighter.code(x), base.code(2.0f * x)) << x;
}

TEST(ToneMap, CodesRiseWithRadiance) {
  const ToneMapper tone(0.0f, ToneCurve::kAces);
  int previous = 0;
  for (float x = 1e-6f; x < 1e4f; x *= 1.001f) {
    EXPECT_GE(tone.code(x), previous) << x;
    previous = tone.code(x);
  }
  EXPECT_EQ(previous, 255);
}

TEST(ToneMap, RowsGiveTheCodesOfEachChannel) {
  // The vectorised row against code() channel by channel, special values included, in every channel position.
  const ToneMapper tone(0.5f, ToneCurve::kAces);
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> values = {0.0f, -0.0f, -1.0f, -inf, inf, std::nanf(""), -std::nanf(""), 1e-45f, 3e38f};
  for (float x = 1e-6f; x < 1e4f; x *= 1.37f) values.push_back(x);
  ImageRgbaF picture(static_cast<int>(values.size()), 3, RgbaF{});
  for (int y = 0; y < 3; ++y)
    for (std::size_t i = 0; i < values.size(); ++i) {
      RgbaF& px = picture.at(static_cast<int>(i), y);
      px = {0.25f, 0.5f, 2.0f, values[(i + 5) % values.size()]};  // alpha is ignored
      (&px.r)[y] = values[i];
    }
  const ImageRgba8 codes = tone.apply(picture);
  for (int y = 0; y < 3; ++y)
    for (std::size_t i = 0; i < values.size(); ++i) {
      const RgbaF& in = picture.at(static_cast<int>(i), y);
      const Rgba8 want{tone.code(in.r), tone.code(in.g), tone.code(in.b), 255};
      EXPECT_EQ(codes.at(static_cast<int>(i), y), want) << "value " << values[i] << " in channel " << y;
    }
}

ImageRgbaF uniform(Rgb rho, float p) {
  return ImageRgbaF(64, 64, RgbaF{rho.r, rho.g, rho.b, p});
}

struct SphereScene {
  Mesh mesh = make_sphere(1.0f, 96, 48);
  glm::mat4 view = glm::lookAt(glm::vec3(0, 0, 6), glm::vec3(0), glm::vec3(0, 1, 0));
  glm::mat4 projection = glm::perspective(glm::radians(25.0f), 1.0f, 1.0f, 20.0f);
  std::vector<SphereLight> lights = {SphereLight{}};  // from the viewer, intensity 1
  RenderLook look;
  SphereScene() {
    look.background = {0, 0, 0, 1};
    look.ambient = Rgb(0.0f);
    look.tone = ToneMapper(0.0f, ToneCurve::kClamp);
  }
};

ImageRgba8 render_sphere(ThreadPool& pool, const SphereScene& s, const Texture& residual, const Brdf* metal,
                         ClearCoat coat) {
  ExhibitRenderer renderer(pool, 256, coat);
  const RenderPiece piece{&s.mesh, &residual, metal, glm::mat4(1.0f)};
  ImageRgba8 out;
  renderer.render({&piece, 1}, s.lights, s.view, s.projection, s.look, 128, 128, out);
  return out;
}

// Pieces are drawn nearest first whatever their order, so that a piece hidden behind another is not shaded
// there: a small sphere in front of a large one shades exactly the large one's pixels, and the picture is the
// same in either order. (Drawn in the given order, far first, the small sphere's pixels were shaded twice.)
TEST(ExhibitRenderer, HiddenPiecesAreNotShaded) {
  ThreadPool pool(2);
  SphereScene s;
  const Mesh far = make_sphere(2.0f, 96, 48);
  const Texture residual = *Texture::from_image(uniform(Rgb(0.5f, 0.3f, 0.2f), 0.3f), true);
  const Lambert lambert(Rgb(0.6f));
  const RenderPiece near_piece{&s.mesh, &residual, &lambert, glm::mat4(1.0f)};
  const RenderPiece far_piece{&far, &residual, &lambert, glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -4))};
  ExhibitRenderer renderer(pool, 256);
  auto render = [&](std::vector<RenderPiece> pieces, ImageRgba8& out) {
    renderer.render(pieces, s.lights, s.view, s.projection, s.look, 128, 128, out);
    return renderer.last_times().fragments_shaded;
  };
  ImageRgba8 alone, far_first, near_first;
  const std::size_t far_alone = render({far_piece}, alone);
  const std::size_t near_alone = render({near_piece}, alone);
  EXPECT_EQ(render({far_piece, near_piece}, far_first), far_alone);
  EXPECT_EQ(render({near_piece, far_piece}, near_first), far_alone);
  EXPECT_GT(near_alone, 3000u);  // the small sphere covers thousands of the large one's pixels
  EXPECT_EQ(far_first.pixels().size(), near_first.pixels().size());
  EXPECT_TRUE(std::equal(far_first.pixels().begin(), far_first.pixels().end(), near_first.pixels().begin()));
}

TEST(ExhibitRenderer, UrushiIsLambertianRadianceThroughTheResidual) {
  ThreadPool pool(2);
  SphereScene s;
  const Rgb rho(0.8f, 0.4f, 0.1f);
  const Texture residual = *Texture::from_image(uniform(rho, 0.0f), true);
  const ImageRgba8 picture = render_sphere(pool, s, residual, nullptr, ClearCoat{.strength = 0.0f});
  // Facing the light and the viewer: L = ρ/π · I · cos 0.
  const Rgba8 centre = picture.at(64, 64);
  EXPECT_NEAR(centre.r, linear_to_srgb8(rho.r / kPi), 1);
  EXPECT_NEAR(centre.g, linear_to_srgb8(rho.g / kPi), 1);
  EXPECT_NEAR(centre.b, linear_to_srgb8(rho.b / kPi), 1);
  EXPECT_EQ(picture.at(2, 2).r, 0) << "background";
}

TEST(ExhibitRenderer, LambertianMetalThroughTheSphereMapMatchesTheUrushiPath) {
  // The same Lambertian reflectance once as urushi (residual texture, p = 0) and once as metal (sphere map,
  // p = 1): the multitexture blend must give the same picture up to interpolation (per-vertex Gouraud against
  // per-vertex sphere-map coordinates and a bilinear map). Seen from far away, so that the sphere map's distant
  // viewer holds: up close, sphere-map texgen reflects each vertex's own view ray, and a Lambertian surface
  // looked up that way is shaded as if its normal were tilted by up to half the view ray's angle off the axis
  // (the approximation the ray tracer of a later issue measures).
  ThreadPool pool(2);
  SphereScene s;
  s.view = glm::lookAt(glm::vec3(0, 0, 80), glm::vec3(0), glm::vec3(0, 1, 0));
  s.projection = glm::perspective(glm::radians(1.8f), 1.0f, 70.0f, 90.0f);
  s.lights[0].direction = glm::normalize(glm::vec3(0.5f, 0.6f, 0.62f));
  const Rgb rho(0.7f, 0.5f, 0.3f);
  const Lambert lambert(rho);
  const Texture as_urushi = *Texture::from_image(uniform(rho, 0.0f), true);
  const Texture as_metal = *Texture::from_image(uniform(Rgb(0.0f), 1.0f), true);
  const ImageRgba8 a = render_sphere(pool, s, as_urushi, &lambert, ClearCoat{.strength = 0.0f});
  const ImageRgba8 b = render_sphere(pool, s, as_metal, &lambert, ClearCoat{.strength = 0.0f});
  double total = 0;
  int covered = 0, far = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const int d = std::abs(a.at(x, y).g - b.at(x, y).g);
      if (a.at(x, y).g == 0 && b.at(x, y).g == 0) continue;
      ++covered;
      total += d;
      far += d > 6;
    }
  ASSERT_GT(covered, 2000);
  EXPECT_LT(total / covered, 1.5) << "mean |difference| in codes";
  EXPECT_LT(far, covered / 50) << "pixels more than 6 codes apart";
}

TEST(ExhibitRenderer, CoatAddsAHighlightAtTheMirrorDirection) {
  ThreadPool pool(2);
  SphereScene s;
  const Texture black = *Texture::from_image(uniform(Rgb(0.02f), 0.0f), true);
  const ImageRgba8 bare = render_sphere(pool, s, black, nullptr, ClearCoat{.strength = 0.0f});
  const ImageRgba8 coated = render_sphere(pool, s, black, nullptr, ClearCoat{});
  // Light and viewer both on +z: the highlight sits at the sphere's centre on screen.
  int brightest = 0, bx = 0, by = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x)
      if (coated.at(x, y).g > brightest) brightest = coated.at(x, y).g, bx = x, by = y;
  EXPECT_NEAR(bx, 64, 3);
  EXPECT_NEAR(by, 64, 3);
  EXPECT_GT(brightest, bare.at(64, 64).g + 40) << "a glossy coat's highlight stands far above the black lacquer";
  EXPECT_NEAR(coated.at(64, 20).g, bare.at(64, 20).g, 2) << "away from the highlight the coat adds little";
}

TEST(ExhibitRenderer, SphereMapsAreRemadeOnlyWhenLightsMove) {
  ThreadPool pool(2);
  SphereScene s;
  const Lambert lambert(Rgb(0.5f));
  const Texture residual = *Texture::from_image(uniform(Rgb(0.3f), 0.5f), true);
  ExhibitRenderer renderer(pool, 128);
  RenderPiece piece{&s.mesh, &residual, &lambert, glm::mat4(1.0f)};
  ImageRgba8 out;
  renderer.render({&piece, 1}, s.lights, s.view, s.projection, s.look, 64, 64, out);
  EXPECT_EQ(renderer.last_times().sphere_maps_made, 2) << "the metal's and the coat's";
  piece.model = glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(0, 1, 0));  // the piece turns, the lights stay
  renderer.render({&piece, 1}, s.lights, s.view, s.projection, s.look, 64, 64, out);
  EXPECT_EQ(renderer.last_times().sphere_maps_made, 0);
  s.lights[0].direction = glm::vec3(0.1f, 0.0f, 1.0f);
  renderer.render({&piece, 1}, s.lights, s.view, s.projection, s.look, 64, 64, out);
  EXPECT_EQ(renderer.last_times().sphere_maps_made, 2);
}

TEST(ExhibitRenderer, SameBitsAtOneAndTwoThreads) {
  SphereScene s;
  s.lights[0].direction = glm::normalize(glm::vec3(-0.4f, 0.5f, 0.7f));
  CookTorrance::Params params;
  params.kd = Rgb(0.06f, 0.03f, 0.005f);
  params.ks = Rgb(0.5f, 0.3f, 0.07f);
  const CookTorrance gold(params);
  const Texture residual = *Texture::from_image(uniform(Rgb(0.4f, 0.05f, 0.02f), 0.4f), true);
  ThreadPool one(1), two(2);
  const ImageRgba8 a = render_sphere(one, s, residual, &gold, ClearCoat{});
  const ImageRgba8 b = render_sphere(two, s, residual, &gold, ClearCoat{});
  ASSERT_EQ(a.pixels().size(), b.pixels().size());
  EXPECT_TRUE(std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin(),
                         [](const Rgba8& p, const Rgba8& q) { return p.r == q.r && p.g == q.g && p.b == q.b; }));
}

}  // namespace
}  // namespace urushi

namespace urushi {
namespace {

// quality.samples = 4: the pieces multisampled and resolved before the tone map. The sphere's silhouette gets
// intermediate codes (anti-aliased), its inside stays as at one sample, and the picture is the same bits at
// one, two and three threads.
TEST(ExhibitRenderer, FourSamplesSoftenTheSilhouetteOnly) {
  SphereScene s;
  s.lights[0].direction = glm::normalize(glm::vec3(-0.4f, 0.5f, 0.7f));
  const Texture residual = *Texture::from_image(uniform(Rgb(0.8f, 0.8f, 0.8f), 0.0f), true);
  ThreadPool one(1), two(2), three(3);
  const ImageRgba8 single = render_sphere(two, s, residual, nullptr, ClearCoat{});
  s.look.quality.samples = 4;
  const ImageRgba8 a = render_sphere(one, s, residual, nullptr, ClearCoat{});
  const ImageRgba8 b = render_sphere(two, s, residual, nullptr, ClearCoat{});
  const ImageRgba8 c = render_sphere(three, s, residual, nullptr, ClearCoat{});
  ASSERT_EQ(a.pixels().size(), b.pixels().size());
  EXPECT_TRUE(std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin()));
  EXPECT_TRUE(std::equal(a.pixels().begin(), a.pixels().end(), c.pixels().begin()));
  std::size_t differ = 0, lit = 0;
  for (std::size_t i = 0; i < a.pixels().size(); ++i) {
    differ += !(a.pixels()[i] == single.pixels()[i]);
    lit += single.pixels()[i].r > 0;
  }
  EXPECT_GT(differ, 50u);      // the silhouette's pixels, a few hundred around the disc
  EXPECT_LT(differ, lit / 4);  // but not the inside
}

}  // namespace
}  // namespace urushi
