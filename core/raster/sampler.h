// Texture sampling with llvmpipe's arithmetic (docs/fixed_function.md §9–§12), for one 2×2
// pixel quad at a time (a lane per pixel, see simd.h), so that the level of detail comes from the quad's
// differences as in GL.
//
// RGBA8 bilinear filtering is 8.8 fixed point: q = round_half_even(s·W·256) − 128, i0 = q >> 8, weight q & 255,
// and lerp8(a, b, w) = (a·(256−w) + b·w + 128) >> 8 per channel; all four channels of a texel pair are
// filtered at once in 16-bit lanes (the largest lane value, 255·256 + 128, fits). Float textures are filtered
// in float, as llvmpipe and softpipe do for them.
//
// Quad lanes: 0 = (x, y), 1 = (x+1, y), 2 = (x, y+1), 3 = (x+1, y+1) in window coordinates (y up).
#pragma once

#include <cstdint>
#include <cstring>

#include "core/base/simd.h"
#include "core/raster/state.h"
#include "core/raster/texture.h"

namespace urushi::sampling {

using simd::f32x4;
using simd::i32x4;
using simd::u16x8;

struct QuadCoords {
  f32x4 s, t;
};

// One float RGBA per lane, channel by channel; for RGBA8 textures texel · float(1/255), as llvmpipe converts.
struct QuadTexels {
  f32x4 r, g, b, a;
};

// The lanes llvmpipe takes derivatives from: ddx = TR − TL and ddy = BL − TL in its y-down memory order, i.e.
// the upper row and the left column in GL window coordinates.
inline constexpr int kQuadRef = 2, kQuadRight = 3, kQuadOther = 0;

// λ of docs/fixed_function.md §12: ρ² = max(|d/dx|², |d/dy|²) in texels of level 0, λ = ½·flog2(ρ²) with llvmpipe's
// piecewise-linear log2 read straight off the float's bits: flog2(m·2^e) = e + (m − 1).
// Inlined into each target's samplers (a call costs as much as the arithmetic).
[[gnu::always_inline]] inline float level_of_detail(const QuadCoords& q, int width, int height) {
  float dsx = (q.s[kQuadRight] - q.s[kQuadRef]) * static_cast<float>(width);
  float dtx = (q.t[kQuadRight] - q.t[kQuadRef]) * static_cast<float>(height);
  float dsy = (q.s[kQuadOther] - q.s[kQuadRef]) * static_cast<float>(width);
  float dty = (q.t[kQuadOther] - q.t[kQuadRef]) * static_cast<float>(height);
  float rho_x2 = dsx * dsx + dtx * dtx, rho_y2 = dsy * dsy + dty * dty;
  float rho2 = rho_x2 > rho_y2 ? rho_x2 : rho_y2;
  if (!(rho2 > 0.0f)) return -128.0f;  // zero or NaN derivatives: magnification
  if (rho2 > 3.0e38f) rho2 = 3.0e38f;
  std::int32_t bits;
  std::memcpy(&bits, &rho2, sizeof bits);
  return 0.5f * (static_cast<float>(bits) * (1.0f / 8388608.0f) - 127.0f);
}

// Bilinear filter of the texels t00 t10 (row j0) and t01 t11 (row j0+1) with 8-bit weights a (towards i0+1)
// and b (towards j0+1): lerp8(lerp8(t00, t10, a), lerp8(t01, t11, a), b) per channel.
inline std::uint32_t bilinear8(std::uint32_t t00, std::uint32_t t10, std::uint32_t t01, std::uint32_t t11,
                               std::uint32_t a, std::uint32_t b) {
  const u16x8 half = u16x8{} + 128;
  // Left texels of both rows in one vector, right texels in the other: one lerp8 gives both rows at once.
  u16x8 left = simd::widen_pair(t00, t01), right = simd::widen_pair(t10, t11);
  u16x8 rows = (left * static_cast<std::uint16_t>(256 - a) + right * static_cast<std::uint16_t>(a) + half) >> 8;
  const u16x8 base{256, 256, 256, 256, 0, 0, 0, 0}, sign{0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF, 1, 1, 1, 1};
  rows *= base + sign * static_cast<std::uint16_t>(b);  // [256−b ×4, b ×4]
  return simd::narrow_low4((rows + simd::swap_halves(rows) + half) >> 8);
}

// lerp8 of two packed texels.
inline std::uint32_t lerp8(std::uint32_t c0, std::uint32_t c1, std::uint32_t w) {
  const u16x8 base{256, 256, 256, 256, 0, 0, 0, 0}, sign{0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF, 1, 1, 1, 1};
  u16x8 v = simd::widen_pair(c0, c1) * (base + sign * static_cast<std::uint16_t>(w));
  return simd::narrow_low4((v + simd::swap_halves(v) + (u16x8{} + 128)) >> 8);
}

// Samples the lanes of `mask` (bit k = lane k); other lanes of `out` are unspecified.
using SampleQuadFn = void (*)(const Texture&, const QuadCoords&, unsigned mask, QuadTexels& out);

// The specialised sampler for a unit's texture format, filter and wrap modes, compiled for the dispatched
// target (core/base/simd_targets.h; the same bits on every target), as are the other selectors' samplers.
SampleQuadFn select_sampler(const Texture& texture, Filter filter, Wrap wrap_s, Wrap wrap_t);

// Two float textures of the same size sampled at the same coordinates with the same filter and wrap modes
// share their texel offsets and weights: both at once, every lane (as the float samplers do anyway). nullptr
// where that does not apply (other formats or sizes, mipmaps).
using SamplePairFn = void (*)(const Texture&, const Texture&, const QuadCoords&, QuadTexels& a, QuadTexels& b);
SamplePairFn select_pair_sampler(const Texture& a, const Texture& b, Filter filter, Wrap wrap_s, Wrap wrap_t);

// For RGBA8 textures, the same sampler returning the lanes' texels packed (no float conversion), for
// texture environments that stay in 8 bits; nullptr for float textures.
using SampleQuad8Fn = void (*)(const Texture&, const QuadCoords&, unsigned mask, simd::u32x4& out);
SampleQuad8Fn select_sampler8(const Texture& texture, Filter filter, Wrap wrap_s, Wrap wrap_t);

// A unit's sampler when its maximum anisotropy is above 1 (sampler_aniso.cpp, docs/fixed_function.md §19):
// llvmpipe's elliptical filter replaces every filter, magnification too, with float results (no 8-bit path);
// the filter only says whether a mip level is chosen (LINEAR_MIPMAP_LINEAR) or level 0 is read.
SampleQuadFn select_aniso_sampler(const Texture& texture, Filter filter, Wrap wrap_s, Wrap wrap_t);
// The anisotropic filter's Gaussian weights, exp(−2·i/1023) for i = 0…1023 as llvmpipe tabulates them.
inline constexpr int kAnisoWeights = 1024;
const float* aniso_weights();
// EXT_texture_filter_anisotropic's limit in llvmpipe (PIPE_CAPF_MAX_TEXTURE_ANISOTROPY).
inline constexpr int kMaxAnisotropy = 16;

}  // namespace urushi::sampling
