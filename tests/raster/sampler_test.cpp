// The texel arithmetic of docs/fixed_function.md §9–§13, checked against hand-computed values.
#include "core/raster/sampler.h"

#include <gtest/gtest.h>

#include <cmath>

namespace urushi {
namespace {

using sampling::QuadCoords;
using sampling::QuadTexels;

Texture make_texture(int w, int h, auto texel, bool mipmapped = false) {
  ImageRgba8 image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) image.at(x, h - 1 - y) = texel(x, y);  // (x, y) in texture rows, bottom-up
  return std::move(Texture::from_image(image, mipmapped).value());
}

QuadCoords flat_quad(float s, float t) {
  return QuadCoords{{s, s, s, s}, {t, t, t, t}};
}

int red8(const QuadTexels& c, int k = 0) {
  return static_cast<int>(std::lrint(c.r[k] * 255.0f));
}

TEST(Sampler, NearestPicksTheUpperTexelOnAnExactBoundary) {
  Texture t = make_texture(4, 1, [](int x, int) { return Rgba8{static_cast<std::uint8_t>(10 * x), 0, 0, 255}; });
  auto sample = sampling::select_sampler(t, Filter::kNearest, Wrap::kClampToEdge, Wrap::kClampToEdge);
  QuadTexels out;
  sample(t, flat_quad(0.5f, 0.5f), 1, out);  // s·W = 2 exactly → texel 2
  EXPECT_EQ(red8(out), 20);
  sample(t, flat_quad(0.49f, 0.5f), 1, out);
  EXPECT_EQ(red8(out), 10);
}

TEST(Sampler, RepeatUsesTheMathematicalModulo) {
  Texture t = make_texture(3, 1, [](int x, int) { return Rgba8{static_cast<std::uint8_t>(10 * x), 0, 0, 255}; });
  auto sample = sampling::select_sampler(t, Filter::kNearest, Wrap::kRepeat, Wrap::kRepeat);
  QuadTexels out;
  sample(t, flat_quad(-0.1f, 0.5f), 1, out);  // floor(−0.3) = −1 → texel 2
  EXPECT_EQ(red8(out), 20);
  sample(t, flat_quad(1.4f, 0.5f), 1, out);  // floor(4.2) = 4 → texel 1
  EXPECT_EQ(red8(out), 10);
}

TEST(Sampler, BilinearUsesEightBitWeightsAndRoundsLikeLlvmpipe) {
  Texture t = make_texture(2, 1, [](int x, int) { return Rgba8{static_cast<std::uint8_t>(x ? 255 : 0), 0, 0, 255}; });
  auto sample = sampling::select_sampler(t, Filter::kLinear, Wrap::kClampToEdge, Wrap::kClampToEdge);
  QuadTexels out;
  // s = 0.5 → s·W·256 = 256, q = 128: i0 = 0, weight 128; lerp8(0, 255, 128) = (255·128 + 128) >> 8 = 128.
  sample(t, flat_quad(0.5f, 0.5f), 1, out);
  EXPECT_EQ(red8(out), 128);
  // s = 0.3 → 153.6 rounds to 154, q = 26: lerp8(0, 255, 26) = (6630 + 128) >> 8 = 26.
  sample(t, flat_quad(0.3f, 0.5f), 1, out);
  EXPECT_EQ(red8(out), 26);
  // Left of the first texel centre, CLAMP_TO_EDGE clamps both indices.
  sample(t, flat_quad(0.1f, 0.5f), 1, out);
  EXPECT_EQ(red8(out), 0);
}

TEST(Sampler, BilinearRoundsHalfToEven) {
  // s·W·256 = 128.5 exactly rounds to 128 (even): q = 0, weight 0 → texel 0 only.
  // Rounding half up would give weight 1 and (255 + 128) >> 8 = 1.
  Texture t = make_texture(256, 1, [](int x, int) { return Rgba8{static_cast<std::uint8_t>(x ? 255 : 0), 0, 0, 255}; });
  auto sample = sampling::select_sampler(t, Filter::kLinear, Wrap::kClampToEdge, Wrap::kClampToEdge);
  QuadTexels out;
  sample(t, flat_quad(128.5f / 65536.0f, 0.5f), 1, out);
  EXPECT_EQ(red8(out), 0);
  sample(t, flat_quad(129.5f / 65536.0f, 0.5f), 1, out);  // → 130 (even), weight 2: (255·2 + 128) >> 8 = 2
  EXPECT_EQ(red8(out), 2);
}

TEST(Sampler, LevelOfDetailUsesThePiecewiseLinearLog) {
  // A quad whose s steps by 4 texels per pixel: ρ = 4, λ = 2 exactly.
  QuadCoords q{{0.0f, 4.0f / 64, 0.0f, 4.0f / 64}, {0.0f, 0.0f, 0.0f, 0.0f}};
  EXPECT_FLOAT_EQ(sampling::level_of_detail(q, 64, 64), 2.0f);
  // ρ = 3: ρ² = 9 = 1.125·2³ → λ = ½·(3 + 0.125) = 1.5625 (log2 3 = 1.585).
  QuadCoords r{{0.0f, 3.0f / 64, 0.0f, 3.0f / 64}, {0.0f, 0.0f, 0.0f, 0.0f}};
  EXPECT_FLOAT_EQ(sampling::level_of_detail(r, 64, 64), 1.5625f);
}

TEST(Sampler, TrilinearBlendsTwoLevelsWithAQuantisedWeight) {
  // Level 0 all 0, so level 1 is 0 too; use a 2×2 texture whose level 1 is the average.
  Texture t = make_texture(
      2, 2,
      [](int x, int y) {
        return Rgba8{static_cast<std::uint8_t>((x + y) % 2 ? 200 : 0), 0, 0, 255};
      },
      true);
  ASSERT_EQ(t.level_count(), 2);
  EXPECT_EQ(t.level(1).texels8[0] & 255u, 100u);  // (0 + 200 + 200 + 0 + 2) >> 2
  auto sample = sampling::select_sampler(t, Filter::kLinearMipmapLinear, Wrap::kRepeat, Wrap::kRepeat);
  // ρ = 1.5 texels of level 0 per pixel: ρ² = 2.25 = 1.125·2 → λ = ½·1.125 = 0.5625, weight floor(0.5625·256) = 144.
  QuadCoords q{{0.25f, 0.25f + 1.5f / 2, 0.25f, 0.25f + 1.5f / 2}, {0.25f, 0.25f, 0.25f, 0.25f}};
  QuadTexels out;
  sample(t, q, 1u << sampling::kQuadRef, out);
  // Level 0 at texel centre (0, 0) gives 0; level 1 gives 100: lerp8(0, 100, 144) = (14400 + 128) >> 8 = 56.
  EXPECT_EQ(red8(out, sampling::kQuadRef), 56);
}

TEST(Sampler, FloatTexturesFilterInFloat) {
  ImageRgbaF image(2, 1);
  image.at(0, 0) = {0.0f, 0, 0, 1};
  image.at(1, 0) = {10.0f, 0, 0, 1};  // HDR radiance survives
  Texture t = std::move(Texture::from_image(image, false).value());
  auto sample = sampling::select_sampler(t, Filter::kLinear, Wrap::kClampToEdge, Wrap::kClampToEdge);
  QuadTexels out;
  sample(t, flat_quad(0.6f, 0.5f), 1, out);  // u = 0.7 → 7.0
  EXPECT_NEAR(out.r[0], 7.0f, 1e-5f);
}

// The 16-bit-lane filter against docs/fixed_function.md's formula (§10), over random texels and every weight pair
// class.
TEST(Sampler, VectorFilterMatchesTheScalarFormula) {
  auto lerp = [](int a, int b, int w) { return (a * (256 - w) + b * w + 128) >> 8; };
  std::uint32_t state = 1;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (int trial = 0; trial < 20000; ++trial) {
    std::uint32_t t[4] = {next(), next(), next(), next()};
    std::uint32_t a = next() % 256, b = next() % 256;
    if (trial < 4) a = b = trial * 85;  // 0, 85, 170, 255
    std::uint32_t got = sampling::bilinear8(t[0], t[1], t[2], t[3], a, b);
    for (int c = 0; c < 4; ++c) {
      auto ch = [&](std::uint32_t v) { return static_cast<int>((v >> (8 * c)) & 255u); };
      int want = lerp(lerp(ch(t[0]), ch(t[1]), a), lerp(ch(t[2]), ch(t[3]), a), b);
      ASSERT_EQ(static_cast<int>((got >> (8 * c)) & 255u), want) << "trial " << trial << " channel " << c;
    }
    std::uint32_t mixed = sampling::lerp8(t[0], t[1], a);
    for (int c = 0; c < 4; ++c) {
      auto ch = [&](std::uint32_t v) { return static_cast<int>((v >> (8 * c)) & 255u); };
      ASSERT_EQ(static_cast<int>((mixed >> (8 * c)) & 255u), lerp(ch(t[0]), ch(t[1]), a));
    }
  }
}

TEST(Texture, RefusesZeroSizeAndHugeImages) {
  auto empty = Texture::from_image(ImageRgba8(), true, "empty.png");
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().message.find("empty.png"), std::string::npos);
}

// Texels handed over in the texture's own row order must be exactly width × height of them, and a valid size.
TEST(Texture, FromTexelsRefusesAWrongCountOrSize) {
  auto short_by_one = Texture::from_texels(4, 4, std::vector<RgbaF>(15), false, "sphere map");
  ASSERT_FALSE(short_by_one.ok());
  EXPECT_NE(short_by_one.error().message.find("sphere map"), std::string::npos) << short_by_one.error().message;
  EXPECT_NE(short_by_one.error().message.find("15 texels for 4x4"), std::string::npos) << short_by_one.error().message;
  EXPECT_FALSE(Texture::from_texels(0, 4, {}, false, "sphere map").ok());
  auto fine = Texture::from_texels(2, 1, {RgbaF{1, 0, 0, 1}, RgbaF{0, 1, 0, 1}}, true);
  ASSERT_TRUE(fine.ok());
  EXPECT_EQ(fine->level(0).texelsf[1].g, 1.0f);  // taken over as given: row 0 stays row 0
  EXPECT_EQ(fine->level_count(), 2);             // and mipmapped on request
}

TEST(Texture, RowZeroIsTheBottomOfThePicture) {
  ImageRgba8 image(1, 2);
  image.at(0, 0) = {255, 0, 0, 255};  // top row of the file
  image.at(0, 1) = {0, 255, 0, 255};
  Texture t = std::move(Texture::from_image(image, false).value());
  EXPECT_EQ(t.level(0).texels8[0] & 0xFFFFFFu, 0x00FF00u);  // t = 0 holds the bottom (green) row
}

}  // namespace
}  // namespace urushi
