#include "core/image/colour.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace urushi {
namespace {

// The IEC 61966-2-1 formulas, written out again independently of colour.cpp.
double reference_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double reference_to_srgb(double l) {
  return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
}

// round_half_even(255 * encoded), clamped; nearbyint rounds half to even in the default rounding mode.
int reference_srgb8(float linear) {
  if (!(linear > 0)) return 0;
  double code = std::nearbyint(255.0 * reference_to_srgb(linear));
  return static_cast<int>(std::clamp(code, 0.0, 255.0));
}

TEST(Colour, TransferFunctionsMatchTheFormula) {
  for (int i = 0; i <= 10000; ++i) {
    float x = static_cast<float>(i) / 10000.0f;
    EXPECT_EQ(srgb_to_linear(x), static_cast<float>(reference_to_linear(x))) << x;
    EXPECT_EQ(linear_to_srgb(x), static_cast<float>(reference_to_srgb(x))) << x;
  }
  EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_EQ(srgb_to_linear(1.0f), 1.0f);
  EXPECT_EQ(linear_to_srgb(1.0f), 1.0f);
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.2140411, 1e-7);
  EXPECT_NEAR(linear_to_srgb(0.5f), 0.7353570, 1e-7);
  EXPECT_FLOAT_EQ(srgb_to_linear(-0.02f), -0.02f / 12.92f);  // linear segment continues below 0
}

TEST(Colour, TransferFunctionsInvertEachOther) {
  for (int i = 0; i <= 1000; ++i) {
    float x = static_cast<float>(i) / 1000.0f;
    EXPECT_NEAR(linear_to_srgb(srgb_to_linear(x)), x, 2e-7) << x;
  }
}

TEST(Colour, EightBitTableHoldsTheExactValues) {
  const auto& table = srgb8_to_linear_table();
  for (int k = 0; k < 256; ++k) {
    EXPECT_EQ(table[k], static_cast<float>(reference_to_linear(k / 255.0))) << k;
    EXPECT_EQ(srgb8_to_linear(static_cast<std::uint8_t>(k)), table[k]);
    if (k > 0) {
      EXPECT_LT(table[k - 1], table[k]);
    }
  }
  EXPECT_EQ(table[0], 0.0f);
  EXPECT_EQ(table[255], 1.0f);
  EXPECT_NEAR(table[128], 0.2158605, 1e-7);
}

TEST(Colour, EveryEightBitCodeSurvivesTheRoundTrip) {
  for (int k = 0; k < 256; ++k) EXPECT_EQ(linear_to_srgb8(srgb8_to_linear(static_cast<std::uint8_t>(k))), k);
}

TEST(Colour, EightBitEncodingIsCorrectlyRoundedAtEveryStep) {
  // The only places the fast path could be wrong are next to the 255 rounding boundaries: check 200 floats
  // either side of each one against the double-precision formula.
  constexpr float kUp = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 255; ++k) {
    float x = static_cast<float>(reference_to_linear((k + 0.5) / 255.0));
    for (int i = 0; i < 200; ++i) x = std::nextafter(x, -kUp);
    for (int i = 0; i < 400; ++i, x = std::nextafter(x, kUp)) {
      ASSERT_EQ(linear_to_srgb8(x), reference_srgb8(x)) << "x = " << x << " near code " << k;
    }
  }
  // And a coarse sweep over the whole range, beyond it and below it.
  for (int i = -1000; i <= 1100000; ++i) {
    float x = static_cast<float>(i) / 1000000.0f;
    ASSERT_EQ(linear_to_srgb8(x), reference_srgb8(x)) << x;
  }
}

TEST(Colour, EightBitEncodingClampsAndMapsNanToZero) {
  EXPECT_EQ(linear_to_srgb8(-1.0f), 0);
  EXPECT_EQ(linear_to_srgb8(2.0f), 255);
  EXPECT_EQ(linear_to_srgb8(std::numeric_limits<float>::infinity()), 255);
  EXPECT_EQ(linear_to_srgb8(-std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(linear_to_srgb8(std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(Colour, UnormConversionRoundsHalfToEvenLikeOpenGl) {
  EXPECT_EQ(float_to_unorm8(0.0f), 0);
  EXPECT_EQ(float_to_unorm8(1.0f), 255);
  EXPECT_EQ(float_to_unorm8(-0.5f), 0);
  EXPECT_EQ(float_to_unorm8(7.0f), 255);
  EXPECT_EQ(float_to_unorm8(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(float_to_unorm8(128.0f / 255.0f), 128);
  // Floats whose product with 255 (in float) is exactly k + 0.5 must go to the even neighbour.
  int ties = 0;
  for (int k = 0; k < 255; ++k) {
    float c = (k + 0.5f) / 255.0f;
    for (int i = 0; i < 4; ++i) c = std::nextafter(c, -2.0f);
    for (int i = 0; i < 9; ++i, c = std::nextafter(c, 2.0f)) {
      if (c * 255.0f != k + 0.5f) continue;
      EXPECT_EQ(float_to_unorm8(c), k % 2 == 0 ? k : k + 1) << "k = " << k;
      ++ties;
    }
  }
  EXPECT_GT(ties, 100);
  for (int i = 0; i <= 100000; ++i) {
    float c = static_cast<float>(i) / 100000.0f;
    ASSERT_EQ(float_to_unorm8(c), static_cast<int>(std::nearbyint(c * 255.0f))) << c;
  }
}

TEST(Colour, ImagesConvertColourButKeepAlphaLinear) {
  ImageRgba8 image(2, 1);
  image.at(0, 0) = {0, 128, 255, 128};
  image.at(1, 0) = {10, 20, 30, 255};
  ImageRgbaF linear = to_linear(image);
  EXPECT_EQ(linear.at(0, 0).g, srgb8_to_linear(128));
  EXPECT_EQ(linear.at(0, 0).b, 1.0f);
  EXPECT_EQ(linear.at(0, 0).a, 128.0f / 255.0f);
  EXPECT_EQ(to_srgb8(linear), image);

  ImageRgbaF plain = to_float(image);
  EXPECT_EQ(plain.at(0, 0).g, 128.0f / 255.0f);
  EXPECT_EQ(plain.at(1, 0).r, 10.0f / 255.0f);
  EXPECT_EQ(to_rgba8(plain), image);

  ImageRgbaF out_of_range(1, 1, RgbaF{-1.0f, 1.5f, 0.5f, 0.25f});
  EXPECT_EQ(to_rgba8(out_of_range).at(0, 0), (Rgba8{0, 255, 128, 64}));  // 127.5 -> 128, 63.75 -> 64
  EXPECT_EQ(to_srgb8(out_of_range).at(0, 0), (Rgba8{0, 255, 188, 64}));
}

}  // namespace
}  // namespace urushi
