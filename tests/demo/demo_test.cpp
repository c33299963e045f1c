// The built-in pictures: the makie photo obeys Eq. 1, and the built-in texture the makie pipeline makes from
// it recovers the pattern's gold coverage and urushi reflectance.
#include <gtest/gtest.h>

#include "core/demo/demo_assets.h"
#include "core/image/colour.h"

namespace urushi {
namespace {

TEST(DemoMakie, DecompositionRecoversThePattern) {
  ThreadPool pool(2);
  const int size = 256;
  const ImageRgba8 texture = make_demo_makie_texture(size);  // the pattern's own p and urushi colour
  const ImageRgbaF residual = make_demo_makie_residual(size, pool);
  ASSERT_EQ(residual.width(), size);
  int gilded = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const Rgba8 t = texture.at(x, y);
      const RgbaF r = residual.at(x, y);
      // p within the 8-bit rounding of the reference texture's alpha.
      ASSERT_NEAR(r.a, t.a / 255.0f, 0.5f / 255.0f + 1e-4f) << x << "," << y;
      gilded += r.a > 0.5f;
      // The residual is (1 − p) times the urushi reflectance: compare in the reference's sRGB codes.
      if (r.a < 0.99f) {
        const float scale = 1.0f / (1.0f - r.a);
        EXPECT_NEAR(linear_to_srgb8(r.r * scale), t.r, 1) << x << "," << y;
        EXPECT_NEAR(linear_to_srgb8(r.g * scale), t.g, 1) << x << "," << y;
      }
    }
  EXPECT_GT(gilded, size * size / 50) << "the pattern has gold";
}

}  // namespace
}  // namespace urushi
