#include "core/image/colour.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace urushi {
namespace {

double srgb_to_linear_exact(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

double linear_to_srgb_exact(double linear) {
  return linear <= 0.0031308 ? linear * 12.92 : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

// thresholds[k] is the smallest float x with 255 * linear_to_srgb(x) >= k + 0.5, so the code for x is the
// number of thresholds <= x. The boundary comes from the inverse curve and is then nudged one float at a
// time until the forward curve itself agrees, so the table is exact by the definition the encoder promises.
// No float lies exactly on a boundary (the values are irrational, or rationals whose denominators are not
// powers of two), so the half-even tie rule never has to decide anything here.
const std::array<float, 255>& srgb8_thresholds() {
  static const std::array<float, 255> thresholds = [] {
    constexpr float kUp = std::numeric_limits<float>::infinity();
    auto reaches = [](float x, int k) { return 255.0 * linear_to_srgb_exact(x) >= k + 0.5; };
    std::array<float, 255> t{};
    for (int k = 0; k < 255; ++k) {
      float x = static_cast<float>(srgb_to_linear_exact((k + 0.5) / 255.0));
      while (!reaches(x, k)) x = std::nextafter(x, kUp);
      while (reaches(std::nextafter(x, -kUp), k)) x = std::nextafter(x, -kUp);
      t[k] = x;
    }
    return t;
  }();
  return thresholds;
}

template <class From, class To, class Convert, class ConvertAlpha>
Image<To> convert(const Image<From>& image, Convert colour, ConvertAlpha alpha) {
  Image<To> out(image.width(), image.height());
  auto in = image.pixels();
  auto dst = out.pixels();
  for (std::size_t i = 0; i < in.size(); ++i) {
    dst[i] = To{colour(in[i].r), colour(in[i].g), colour(in[i].b), alpha(in[i].a)};
  }
  return out;
}

float unorm8_to_float(std::uint8_t code) {
  return static_cast<float>(code) / 255.0f;
}

}  // namespace

float srgb_to_linear(float encoded) {
  return static_cast<float>(srgb_to_linear_exact(encoded));
}

float linear_to_srgb(float linear) {
  return static_cast<float>(linear_to_srgb_exact(linear));
}

const std::array<float, 256>& srgb8_to_linear_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int k = 0; k < 256; ++k) t[k] = static_cast<float>(srgb_to_linear_exact(k / 255.0));
    return t;
  }();
  return table;
}

// The code is the number of thresholds ≤ x. Instead of a binary search, the float's top 16 bits (exponent and
// 7 mantissa bits: intervals 2^−7 wide relative to x) index the count at the interval's lower end, and at most
// two thresholds can follow inside it (near 1 they are 0.9 % apart, wider than an interval).
namespace {
constexpr int kIntervalShift = 16;
constexpr std::uint32_t kOneKey = 0x3F800000u >> kIntervalShift;  // the key of 1.0f: everything above is 255

const std::array<std::uint8_t, kOneKey>& srgb8_interval_codes() {
  static const std::array<std::uint8_t, kOneKey> codes = [] {
    const auto& thresholds = srgb8_thresholds();
    std::array<std::uint8_t, kOneKey> c{};
    for (std::uint32_t key = 0; key < kOneKey; ++key) {
      const float lower = std::bit_cast<float>(key << kIntervalShift);
      c[key] =
          static_cast<std::uint8_t>(std::upper_bound(thresholds.begin(), thresholds.end(), lower) - thresholds.begin());
    }
    return c;
  }();
  return codes;
}
}  // namespace

std::uint8_t linear_to_srgb8(float linear) {
  if (!(linear > 0.0f)) return 0;  // also NaN
  const std::uint32_t key = std::bit_cast<std::uint32_t>(linear) >> kIntervalShift;
  if (key >= kOneKey) return 255;
  const auto& thresholds = srgb8_thresholds();
  unsigned code = srgb8_interval_codes()[key];
  while (code < 255 && thresholds[code] <= linear) ++code;
  return static_cast<std::uint8_t>(code);
}

ImageRgbaF to_linear(const ImageRgba8& image) {
  return convert<Rgba8, RgbaF>(image, srgb8_to_linear, unorm8_to_float);
}

ImageRgba8 to_srgb8(const ImageRgbaF& image) {
  return convert<RgbaF, Rgba8>(image, linear_to_srgb8, float_to_unorm8);
}

ImageRgbaF to_float(const ImageRgba8& image) {
  return convert<Rgba8, RgbaF>(image, unorm8_to_float, unorm8_to_float);
}

ImageRgba8 to_rgba8(const ImageRgbaF& image) {
  return convert<RgbaF, Rgba8>(image, float_to_unorm8, float_to_unorm8);
}

}  // namespace urushi
