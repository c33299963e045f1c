// Conversions between stored 8-bit colour and the linear floating-point values shading works in.
// The sRGB transfer functions are the exact IEC 61966-2-1 piecewise curves, evaluated in double and
// rounded once to float. The 8-bit paths are table-driven yet exact: decoding is a 256-entry table of
// those same values, and encoding searches the 255 linear-space thresholds where the correctly rounded
// 8-bit code changes, so linear_to_srgb8(x) is always round_half_even(255 * linear_to_srgb(x)) without
// a pow() per pixel. Two families are kept apart on purpose: to_linear/to_srgb8 apply the transfer
// curve (colour textures, display output); to_float/to_rgba8 only rescale (data textures, and matching
// OpenGL's unorm8 conversion, which golden images made with llvmpipe depend on bit for bit).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "core/image/image.h"

namespace urushi {

// Exact sRGB curves on one channel. Inputs below 0 follow the linear segment; nothing is clamped.
float srgb_to_linear(float encoded);
float linear_to_srgb(float linear);

// 8-bit sRGB code -> linear value; entry k is srgb_to_linear(k / 255) computed exactly.
const std::array<float, 256>& srgb8_to_linear_table();
inline float srgb8_to_linear(std::uint8_t code) {
  return srgb8_to_linear_table()[code];
}

// Linear value -> correctly rounded 8-bit sRGB code; clamps to [0, 255], NaN gives 0.
std::uint8_t linear_to_srgb8(float linear);

// OpenGL float -> unorm8: round_half_even(value * 255) with the product taken in float, clamped; NaN -> 0.
inline std::uint8_t float_to_unorm8(float value) {
  const float scaled = value * 255.0f;
  if (!(scaled > 0.0f)) return 0;  // also NaN
  if (scaled >= 255.0f) return 255;
  return static_cast<std::uint8_t>(std::lrint(scaled));  // default rounding mode: half to even
}

// With the sRGB curve on R, G, B; alpha is always linear (a / 255 and float_to_unorm8).
ImageRgbaF to_linear(const ImageRgba8& image);
ImageRgba8 to_srgb8(const ImageRgbaF& image);

// Plain rescaling of every channel, no transfer curve.
ImageRgbaF to_float(const ImageRgba8& image);
ImageRgba8 to_rgba8(const ImageRgbaF& image);

}  // namespace urushi
