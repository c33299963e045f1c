// The kiosk's shadows (core/render/shadow_pass.h) on the built-in exhibit: lit by its key light alone, the tray
// is darker inside the cup's shadow than outside it and nothing is brighter for the shadows; lit by all four,
// the cup's shadow loses about the key light's share; and the frame is the same bits at any thread count and on
// every instruction set, both ways.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "core/base/simd_targets.h"
#include "core/base/thread_pool.h"
#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"
#include "core/render/exhibit_scene.h"
#include "core/render/radiance_resolve.h"
#include "core/render/shadow_pass.h"

namespace urushi {
namespace {

constexpr int kWidth = 320, kHeight = 180;
// Every test at one sample and at the default level's four (whose partly covered pixels are shaded at their
// centre: radiance_resolve.h).
class KioskShadows : public ::testing::TestWithParam<int> {};

// `all_lights`: the exhibit's four (the key light in a pass of its own); otherwise the key light alone (its mask).
ImageRgba8 frame(int samples, unsigned threads, bool shadows, bool all_lights = false, bool every_light = false) {
  ThreadPool pool(threads);
  auto loaded = load_exhibit(builtin_exhibit());
  EXPECT_TRUE(loaded.ok());
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  EXPECT_TRUE(scene.ok());
  const Pose pose = (*scene)->interaction_settings().home;
  const SceneView view = (*scene)->view(pose, kWidth, kHeight);
  std::vector<SphereLight> lights = (*scene)->lights(pose, view);
  if (!all_lights) lights.resize(1);  // the room's key light
  RenderLook look = (*scene)->look();
  look.quality.shadows = shadows;
  look.quality.samples = samples;
  look.quality.shadow_every_light = every_light;
  ExhibitRenderer renderer(pool);
  ImageRgba8 out(kWidth, kHeight);
  renderer.render((*scene)->pieces(pose), lights, view.view, view.projection, look, kWidth, kHeight, out);
  return out;
}

int brightness(const Rgba8& p) {
  return p.r + p.g + p.b;
}

TEST(KioskShadowsKey, TheKeyLightIsTheBrightest) {
  SphereLight a, b;
  a.intensity = 2.5f;
  b.intensity = 2.0f;
  EXPECT_EQ(key_light(std::vector<SphereLight>{b, a}), 1u);
  EXPECT_EQ(key_light(std::vector<SphereLight>{}), 0u);
}

TEST_P(KioskShadows, TheTrayIsDarkerInsideTheCupsShadow) {
  const ImageRgba8 off = frame(GetParam(), 2, false), on = frame(GetParam(), 2, true);
  long darker = 0, brighter = 0;
  for (std::size_t i = 0; i < on.size(); ++i) {
    darker += brightness(on.pixels()[i]) * 2 < brightness(off.pixels()[i]);
    brighter += brightness(on.pixels()[i]) > brightness(off.pixels()[i]);
  }
  EXPECT_EQ(brighter, 0);
  EXPECT_GT(darker, on.size() / 50) << "the box's and the cup's shadows cover a few percent of the frame";
  // The cup's shadow on the tray: from the cup towards the upper left of the picture (the key light shines
  // from the front right), between the cup and the box.
  int inside_off = 0, inside_on = 0;
  for (int y = 95; y < 110; ++y)
    for (int x = 175; x < 190; ++x) {
      inside_off += brightness(off.row(y)[static_cast<std::size_t>(x)]);
      inside_on += brightness(on.row(y)[static_cast<std::size_t>(x)]);
    }
  EXPECT_LT(inside_on * 2, inside_off);
}

int cup_shadow(const ImageRgba8& picture) {
  int sum = 0;
  for (int y = 95; y < 110; ++y)
    for (int x = 175; x < 190; ++x) sum += brightness(picture.row(y)[static_cast<std::size_t>(x)]);
  return sum;
}

TEST_P(KioskShadows, WithEveryLightTheKeyLightsShareIsTheShadowedOne) {
  const ImageRgba8 off = frame(GetParam(), 2, false, true), on = frame(GetParam(), 2, true, true),
                   key_off = frame(GetParam(), 2, false);
  // The other lights still light the cup's shadow: darker than without shadows, by about the key's share.
  EXPECT_LT(cup_shadow(on), cup_shadow(off));
  EXPECT_GT(cup_shadow(on), cup_shadow(off) - cup_shadow(key_off) - 15 * 15 * 3 * 4);
}

// One lamp in a room (the built-in gallery), the key light's design: the lamp's shadow takes the lamp's light
// away and leaves the room's; a mask over the whole pass took the room's too.
TEST_P(KioskShadows, ALampsShadowLeavesTheRoomsLight) {
  ThreadPool pool(2);
  Exhibit exhibit = builtin_exhibit();
  exhibit.environment.file = "gallery";
  auto loaded = load_exhibit(exhibit);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  const Pose pose = (*scene)->interaction_settings().home;
  const SceneView view = (*scene)->view(pose, kWidth, kHeight);
  std::vector<SphereLight> lights = (*scene)->lights(pose, view);
  lights.resize(1);  // the room's key light
  auto draw = [&](bool shadows, float lamp) {
    std::vector<SphereLight> these = lights;
    these[0].intensity *= lamp;
    RenderLook look = (*scene)->look(pose, view);
    EXPECT_FALSE(look.room.empty());
    look.quality.shadows = shadows;
    look.quality.samples = GetParam();
    look.quality.shadow_every_light = false;
    ExhibitRenderer renderer(pool);
    ImageRgba8 out(kWidth, kHeight);
    renderer.render((*scene)->pieces(pose), these, view.view, view.projection, look, kWidth, kHeight, out);
    return out;
  };
  const ImageRgba8 shadowed = draw(true, 1.0f), unshadowed = draw(false, 1.0f), room_alone = draw(false, 1e-6f);
  EXPECT_LT(cup_shadow(shadowed), cup_shadow(unshadowed));
  EXPECT_GE(cup_shadow(shadowed), cup_shadow(room_alone) - 15 * 15 * 3) << "the room's light is kept in the shadow";
}

TEST_P(KioskShadows, SameBitsAtAnyThreadCountAndOnEveryTarget) {
  for (const bool all_lights : {false, true}) {
    const ImageRgba8 one = frame(GetParam(), 1, true, all_lights);
    auto same = [&](const ImageRgba8& other) {
      return std::memcmp(one.pixels().data(), other.pixels().data(), one.pixels().size_bytes()) == 0;
    };
    EXPECT_TRUE(same(frame(GetParam(), 2, true, all_lights))) << all_lights;
    EXPECT_TRUE(same(frame(GetParam(), 3, true, all_lights))) << all_lights;
    for (const std::int64_t target : simd::available_targets()) {
      simd::force_target(target);
      const ImageRgba8 on_target = frame(GetParam(), 2, true, all_lights);
      simd::force_target(0);
      EXPECT_TRUE(same(on_target)) << simd::target_name(target) << " " << all_lights;
    }
  }
}

// A silhouette pixel whose fourth sample was shaded at the centre, off the triangle, to a negative colour: the
// plain resolve's mean (0.15) grows with the shadow's mask (a mask of ½ makes it 0.275); clamped at zero first,
// the mean is 0.3 unshadowed and 0.3 with the mask, and never more. A pixel without negative samples keeps the
// plain resolve's bits.
TEST(KioskShadowsResolve, ANegativeSampleNeitherDarkensNorBrightensUnderTheMask) {
  ThreadPool pool(2);
  auto resolved = [&](float mask) {
    Framebuffer frame(2, 1, Framebuffer::Format::kRgbaF, 4);
    for (int s = 0; s < 4; ++s) {
      const float c = s < 3 ? 0.4f : -0.6f;
      frame.sample_plane(s).colourf_row(0)[0] = {c * mask, c * mask, c * mask, 1.0f};
      frame.sample_plane(s).colourf_row(0)[1] = {0.1f * static_cast<float>(s + 1), 0.3f, 0.7f, 1.0f};
    }
    Framebuffer out;
    resolve_radiance(frame, out, pool);
    Framebuffer plain = frame.resolve();
    EXPECT_EQ(std::memcmp(&out.colourf_row(0)[1], &plain.colourf_row(0)[1], sizeof(RgbaF)), 0);
    return out.colourf_row(0)[0].r;
  };
  EXPECT_FLOAT_EQ(resolved(1.0f), 0.3f);
  EXPECT_LE(resolved(0.5f), resolved(1.0f));
  EXPECT_FLOAT_EQ(resolved(0.5f), 0.15f);
}

// Every light's mask (shadow_mask.h) on the four lights: nothing brighter than without shadows, the cup's
// shadow darker than the key light's pass makes it (the light from behind is shadowed too), the same bits at
// any thread count and on every instruction set.
TEST_P(KioskShadows, EveryLightsMaskDarkensAndIsTheSameBitsEverywhere) {
  const ImageRgba8 off = frame(GetParam(), 2, false, true), key = frame(GetParam(), 2, true, true),
                   every = frame(GetParam(), 2, true, true, true);
  long brighter = 0, darker = 0;
  for (std::size_t i = 0; i < every.size(); ++i) {
    brighter += brightness(every.pixels()[i]) > brightness(off.pixels()[i]);
    darker += brightness(every.pixels()[i]) * 4 < brightness(off.pixels()[i]) * 3;
  }
  EXPECT_EQ(brighter, 0);
  EXPECT_GT(darker, every.size() / 50) << "the pieces' shadows cover a few percent of the frame";
  EXPECT_LT(cup_shadow(every), cup_shadow(key));
  auto same = [&](const ImageRgba8& other) {
    return std::memcmp(every.pixels().data(), other.pixels().data(), every.pixels().size_bytes()) == 0;
  };
  EXPECT_TRUE(same(frame(GetParam(), 1, true, true, true)));
  EXPECT_TRUE(same(frame(GetParam(), 3, true, true, true)));
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    const ImageRgba8 on_target = frame(GetParam(), 2, true, true, true);
    simd::force_target(0);
    EXPECT_TRUE(same(on_target)) << simd::target_name(target);
  }
}

INSTANTIATE_TEST_SUITE_P(Samples, KioskShadows, ::testing::Values(1, 4));

}  // namespace
}  // namespace urushi
