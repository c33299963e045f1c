// Texture sampling with llvmpipe's arithmetic (FIXED_FUNCTION.md, "Texel addressing" onwards), for one 2×2
// pixel quad at a time so that the level of detail can be taken from the quad's differences, as GL does.
//
// RGBA8 bilinear filtering is 8.8 fixed point: q = round_half_even(s·W·256) − 128, i0 = q >> 8, weight q & 255,
// and lerp8(a, b, w) = (a·(256−w) + b·w + 128) >> 8. All four channels of a texel are filtered at once in one
// 64-bit word holding a 16-bit lane per channel (the largest lane value, 255·256 + 128, fits). Float textures
// are filtered in float, as softpipe and llvmpipe do for them.
//
// Quad pixel order: 0 = (x, y), 1 = (x+1, y), 2 = (x, y+1), 3 = (x+1, y+1) in window coordinates (y up).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/raster/state.h"
#include "core/raster/texture.h"

namespace urushi::sampling {

struct Quad {
  float s[4];
  float t[4];
};

// One float RGBA per pixel; for RGBA8 textures the exact texel/255.
struct QuadColour {
  float rgba[4][4];
};

// Which pixel of the quad the derivatives are taken from. llvmpipe takes ddx = TR − TL and ddy = BL − TL in its
// y-down memory order, i.e. from the upper row and the left column in GL window coordinates.
inline constexpr int kQuadRef = 2, kQuadRight = 3, kQuadOther = 0;

inline std::int32_t round_half_even(float x) { return static_cast<std::int32_t>(std::lrint(x)); }

// Clamp before converting so that absurd coordinates cannot overflow the integer conversion.
inline float clamp_coordinate(float x) { return std::fmin(std::fmax(x, -1073741824.0f), 1073741824.0f); }

template <Wrap wrap>
inline int wrap_index(int i, int size) {
  if constexpr (wrap == Wrap::kRepeat) {
    if ((size & (size - 1)) == 0) return i & (size - 1);
    int m = i % size;
    return m < 0 ? m + size : m;
  } else {
    return i < 0 ? 0 : (i >= size ? size - 1 : i);
  }
}

inline std::uint64_t unpack8(std::uint32_t p) {
  std::uint64_t x = p;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
  return (x | (x << 8)) & 0x00FF00FF00FF00FFull;
}

inline std::uint64_t lerp8(std::uint64_t a, std::uint64_t b, std::uint32_t w) {
  return ((a * (256u - w) + b * w + 0x0080008000800080ull) >> 8) & 0x00FF00FF00FF00FFull;
}

inline const float* unorm8_table() {
  static const auto table = [] {
    struct T {
      float v[256];
    } t{};
    for (int i = 0; i < 256; ++i) t.v[i] = static_cast<float>(i) / 255.0f;
    return t;
  }();
  return table.v;
}

inline void store_unpacked(std::uint64_t x, float out[4]) {
  const float* unorm = unorm8_table();
  out[0] = unorm[x & 255];
  out[1] = unorm[(x >> 16) & 255];
  out[2] = unorm[(x >> 32) & 255];
  out[3] = unorm[(x >> 48) & 255];
}

// λ of FIXED_FUNCTION.md: ρ² = max(|d/dx|², |d/dy|²) in texels of level 0, λ = ½·flog2(ρ²) with llvmpipe's
// piecewise-linear log2 read straight off the float's bits: flog2(m·2^e) = e + (m − 1).
inline float level_of_detail(const Quad& q, int width, int height) {
  float dsx = (q.s[kQuadRight] - q.s[kQuadRef]) * static_cast<float>(width);
  float dtx = (q.t[kQuadRight] - q.t[kQuadRef]) * static_cast<float>(height);
  float dsy = (q.s[kQuadOther] - q.s[kQuadRef]) * static_cast<float>(width);
  float dty = (q.t[kQuadOther] - q.t[kQuadRef]) * static_cast<float>(height);
  float rho2 = std::fmax(dsx * dsx + dtx * dtx, dsy * dsy + dty * dty);
  if (!(rho2 > 0.0f)) return -128.0f;  // zero or NaN derivatives: magnification
  if (rho2 > 3.0e38f) rho2 = 3.0e38f;
  std::int32_t bits;
  std::memcpy(&bits, &rho2, sizeof bits);
  return 0.5f * (static_cast<float>(bits) * (1.0f / 8388608.0f) - 127.0f);
}

template <Wrap ws, Wrap wt>
inline std::uint64_t bilinear8(const Texture::Level& level, float s, float t) {
  std::int32_t qs = round_half_even(clamp_coordinate(s * static_cast<float>(level.width) * 256.0f)) - 128;
  std::int32_t qt = round_half_even(clamp_coordinate(t * static_cast<float>(level.height) * 256.0f)) - 128;
  int i0 = qs >> 8, j0 = qt >> 8;
  std::uint32_t a = static_cast<std::uint32_t>(qs) & 255u, b = static_cast<std::uint32_t>(qt) & 255u;
  int x0 = wrap_index<ws>(i0, level.width), x1 = wrap_index<ws>(i0 + 1, level.width);
  int y0 = wrap_index<wt>(j0, level.height), y1 = wrap_index<wt>(j0 + 1, level.height);
  const std::uint32_t* row0 = level.texels8.data() + static_cast<std::size_t>(y0) * level.width;
  const std::uint32_t* row1 = level.texels8.data() + static_cast<std::size_t>(y1) * level.width;
  std::uint64_t r0 = lerp8(unpack8(row0[x0]), unpack8(row0[x1]), a);
  std::uint64_t r1 = lerp8(unpack8(row1[x0]), unpack8(row1[x1]), a);
  return lerp8(r0, r1, b);
}

template <Wrap ws, Wrap wt>
inline RgbaF bilinearf(const Texture::Level& level, float s, float t) {
  float u = s * static_cast<float>(level.width) - 0.5f, v = t * static_cast<float>(level.height) - 0.5f;
  float fu = std::floor(clamp_coordinate(u)), fv = std::floor(clamp_coordinate(v));
  float a = u - fu, b = v - fv;
  int i0 = static_cast<int>(fu), j0 = static_cast<int>(fv);
  int x0 = wrap_index<ws>(i0, level.width), x1 = wrap_index<ws>(i0 + 1, level.width);
  int y0 = wrap_index<wt>(j0, level.height), y1 = wrap_index<wt>(j0 + 1, level.height);
  auto at = [&](int x, int y) { return level.texelsf[static_cast<std::size_t>(y) * level.width + x]; };
  RgbaF p00 = at(x0, y0), p10 = at(x1, y0), p01 = at(x0, y1), p11 = at(x1, y1);
  auto mix = [&](float c00, float c10, float c01, float c11) {
    float r0 = c00 + (c10 - c00) * a, r1 = c01 + (c11 - c01) * a;
    return r0 + (r1 - r0) * b;
  };
  return {mix(p00.r, p10.r, p01.r, p11.r), mix(p00.g, p10.g, p01.g, p11.g), mix(p00.b, p10.b, p01.b, p11.b),
          mix(p00.a, p10.a, p01.a, p11.a)};
}

template <Wrap ws, Wrap wt>
inline int nearest_offset(const Texture::Level& level, float s, float t) {
  int i = static_cast<int>(std::floor(clamp_coordinate(s * static_cast<float>(level.width))));
  int j = static_cast<int>(std::floor(clamp_coordinate(t * static_cast<float>(level.height))));
  return wrap_index<wt>(j, level.height) * level.width + wrap_index<ws>(i, level.width);
}

inline void store(const RgbaF& p, float out[4]) {
  out[0] = p.r;
  out[1] = p.g;
  out[2] = p.b;
  out[3] = p.a;
}

// Samples the pixels of `mask` (bit k = quad pixel k).
template <Filter filter, Wrap ws, Wrap wt, Texture::Format format>
void sample_quad(const Texture& texture, const Quad& q, unsigned mask, QuadColour& out) {
  const Texture::Level& base = texture.level(0);
  if constexpr (filter == Filter::kNearest) {
    for (int k = 0; k < 4; ++k) {
      if (!(mask & (1u << k))) continue;
      int offset = nearest_offset<ws, wt>(base, q.s[k], q.t[k]);
      if constexpr (format == Texture::Format::kRgba8)
        store_unpacked(unpack8(base.texels8[static_cast<std::size_t>(offset)]), out.rgba[k]);
      else
        store(base.texelsf[static_cast<std::size_t>(offset)], out.rgba[k]);
    }
    return;
  } else {
    int lower = 0, upper = 0;
    std::uint32_t weight = 0;  // of the upper level, in 1/256
    float weightf = 0.0f;
    if constexpr (filter == Filter::kLinearMipmapLinear) {
      float lambda = level_of_detail(q, base.width, base.height);
      float max_level = static_cast<float>(texture.level_count() - 1);
      if (lambda > 0.0f) {
        lambda = std::fmin(lambda, max_level);
        float d = std::floor(lambda);
        lower = static_cast<int>(d);
        upper = std::min(lower + 1, texture.level_count() - 1);
        weightf = lambda - d;
        weight = static_cast<std::uint32_t>(weightf * 256.0f);
      }
    }
    const Texture::Level& l0 = texture.level(lower);
    const Texture::Level& l1 = texture.level(upper);
    for (int k = 0; k < 4; ++k) {
      if (!(mask & (1u << k))) continue;
      if constexpr (format == Texture::Format::kRgba8) {
        std::uint64_t c = bilinear8<ws, wt>(l0, q.s[k], q.t[k]);
        if (weight != 0) c = lerp8(c, bilinear8<ws, wt>(l1, q.s[k], q.t[k]), weight);
        store_unpacked(c, out.rgba[k]);
      } else {
        RgbaF c = bilinearf<ws, wt>(l0, q.s[k], q.t[k]);
        if (weightf != 0.0f) {
          RgbaF d = bilinearf<ws, wt>(l1, q.s[k], q.t[k]);
          c = {c.r + (d.r - c.r) * weightf, c.g + (d.g - c.g) * weightf, c.b + (d.b - c.b) * weightf,
               c.a + (d.a - c.a) * weightf};
        }
        store(c, out.rgba[k]);
      }
    }
  }
}

using SampleQuadFn = void (*)(const Texture&, const Quad&, unsigned, QuadColour&);

// The specialised sampler for a unit's texture format, filter and wrap modes.
SampleQuadFn select_sampler(const Texture& texture, Filter filter, Wrap wrap_s, Wrap wrap_t);

}  // namespace urushi::sampling
