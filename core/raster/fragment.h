// The fragment stage: a triangle's attribute planes evaluated per 2×2 pixel quad (one 4-lane vector per
// attribute, simd.h), its texture units sampled (sampler.h) and combined by their texture environments, GL 1.3's
// fixed-function fragment colour. FragmentProgram resolves once per draw what the stage does (the samplers,
// the coverage pass, the exact 8-bit path of the unlit makie pass); shade_quad and shade_quad8 are the per-quad
// work that the tile passes (tiles.h) inline, and shade_visible is the deferred pass's second phase.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/base/simd.h"
#include "core/image/colour.h"
#include "core/raster/bins.h"
#include "core/raster/coverage.h"
#include "core/raster/framebuffer.h"
#include "core/raster/sampler.h"
#include "core/raster/setup.h"
#include "core/raster/shadow_sampler.h"
#include "core/raster/state.h"

namespace urushi::raster {

struct UnitProgram {
  const Texture* texture;
  sampling::SampleQuadFn sample;
  sampling::SampleQuad8Fn sample8;     // RGBA8 textures only
  sampling::SamplePairFn sample_pair;  // samples this unit and the next one together, when set
  TexEnv env;
  int plane;                                 // of s/w; t/w follows (and r/w, q/w when projective)
  bool projective = false;                   // eye-linear texgen: s/q, t/q (and r/q) per fragment
  sampling::SampleShadowFn sample_shadow{};  // depth textures (shadow_sampler.h) instead of `sample`
};

struct FragmentProgram;
using ShadeVisibleFn = std::size_t (*)(const FragmentProgram& program, const Chunk* chunks, const std::uint32_t* ids,
                                       int tx0, int ty0, int dirty_x0, int dirty_y0, int dirty_x1, int dirty_y1,
                                       Framebuffer& fb);

// The same for every sample of a multisampled target (ids[s]: sample s's triangle ids).
using ShadeVisibleSamplesFn = std::size_t (*)(const FragmentProgram& program, const Chunk* chunks,
                                              const std::uint32_t* const* ids, int tx0, int ty0, int dirty_x0,
                                              int dirty_y0, int dirty_x1, int dirty_y1, Framebuffer& fb);

// Everything the fragment stage needs, resolved once per draw.
struct FragmentProgram {
  FragmentProgram(const DrawState& state, Framebuffer::Format target);
  AttributeLayout layout;
  CoverFn cover;
  CoverSamplesFn cover_samples;  // for multisampled targets
  UnitProgram units[kMaxTextureUnits]{};
  bool eight_bit = false;                      // shade_quad8 computes this draw's colours exactly
  bool clamp_fragments;                        // the texture environment clamps (FIXED_ONLY: 8-bit targets)
  bool gouraud_only = layout.unit_count == 0;  // no texture: colours need no quads (blend_gouraud)
  ShadeVisibleFn shade_visible;  // the deferred pass's second phase (fragment.cpp), for the dispatched target
  ShadeVisibleSamplesFn shade_visible_samples;  // the same for a multisampled target
};

using simd::f32x4;

// A quad's colours, channel by channel, one lane per pixel.
struct QuadColour {
  f32x4 r, g, b, a;
};

// `clamp`: GL_CLAMP_FRAGMENT_COLOR's default, FIXED_ONLY (ARB_color_buffer_float), clamps the texture
// environment's results for 8-bit targets only; into a float target ADD's highlights keep their radiance.
[[gnu::always_inline]] inline void apply_env(TexEnv env, const sampling::QuadTexels& t, QuadColour& p, bool clamp) {
  const f32x4 one = f32x4{} + 1.0f;
  switch (env) {
    case TexEnv::kReplace:
      p = {t.r, t.g, t.b, t.a};
      break;
    case TexEnv::kModulate:
      p = {p.r * t.r, p.g * t.g, p.b * t.b, p.a * t.a};
      break;
    case TexEnv::kDecal:
      p.r = p.r * (one - t.a) + t.r * t.a;
      p.g = p.g * (one - t.a) + t.g * t.a;
      p.b = p.b * (one - t.a) + t.b * t.a;
      break;
    case TexEnv::kAdd:
      p.r += t.r;
      p.g += t.g;
      p.b += t.b;
      if (clamp) {
        p.r = simd::clamp(p.r, -1e30f, 1.0f);
        p.g = simd::clamp(p.g, -1e30f, 1.0f);
        p.b = simd::clamp(p.b, -1e30f, 1.0f);
      }
      p.a = p.a * t.a;
      break;
    case TexEnv::kCombineInterpolate:  // Arg0·Arg2 + Arg1·(1 − Arg2): texture, PREVIOUS, PREVIOUS alpha
      p.r = t.r * p.a + p.r * (one - p.a);
      p.g = t.g * p.a + p.g * (one - p.a);
      p.b = t.b * p.a + p.b * (one - p.a);
      break;
  }
}

// A triangle's attribute planes at the four pixel centres of the quad whose lower-left pixel is (qx, qy),
// perspective-correct: plane(f/w) / plane(1/w).
struct QuadPlanes {
  QuadPlanes(TriangleAttributes a, int qx, int qy)
      : attr(a),
        dx((f32x4{0, 1, 0, 1} + static_cast<float>(qx)) + 0.5f - a.x0()),
        dy((f32x4{0, 0, 1, 1} + static_cast<float>(qy)) + 0.5f - a.y0()),
        w(1.0f / linear(0)) {}
  f32x4 linear(int k) const {
    const Plane p = attr.plane(k);
    return p.a0 + p.ax * dx + p.ay * dy;
  }
  f32x4 operator[](int k) const { return linear(k) * w; }
  sampling::QuadCoords coords(int plane) const { return {(*this)[plane], (*this)[plane + 1]}; }

  TriangleAttributes attr;
  f32x4 dx, dy, w;
};

// Colours of the pixels of `mask` in the quad whose lower-left pixel is (qx, qy).
[[gnu::always_inline]] inline void shade_quad(const FragmentProgram& program, TriangleAttributes attr, int qx, int qy,
                                              unsigned mask, QuadColour& out) {
  const QuadPlanes planes(attr, qx, qy);
  if (program.layout.colour) {
    out = {planes[1], planes[2], planes[3], planes[4]};
  } else {
    const f32x4 one = f32x4{} + 1.0f;
    out = {one, one, one, one};
  }
  for (int u = 0; u < program.layout.unit_count; ++u) {
    const UnitProgram& unit = program.units[u];
    sampling::QuadTexels texel;
    if (unit.sample_pair) {
      const UnitProgram& next = program.units[u + 1];
      sampling::QuadTexels next_texel;
      unit.sample_pair(*unit.texture, *next.texture, planes.coords(unit.plane), texel, next_texel);
      apply_env(unit.env, texel, out, program.clamp_fragments);
      apply_env(next.env, next_texel, out, program.clamp_fragments);
      ++u;
      continue;
    }
    if (unit.projective) {
      // TXP, as Mesa lowers it: the coordinates times 1/q (docs/fixed_function.md §18).
      const f32x4 inv_q = 1.0f / planes[unit.plane + 3];
      const sampling::QuadCoords st{planes[unit.plane] * inv_q, planes[unit.plane + 1] * inv_q};
      if (unit.sample_shadow)
        unit.sample_shadow(*unit.texture, st, planes[unit.plane + 2] * inv_q, mask, texel);
      else
        unit.sample(*unit.texture, st, mask, texel);
    } else if (unit.sample_shadow) {
      unit.sample_shadow(*unit.texture, planes.coords(unit.plane), f32x4{}, mask, texel);
    } else {
      unit.sample(*unit.texture, planes.coords(unit.plane), mask, texel);
    }
    apply_env(unit.env, texel, out, program.clamp_fragments);
  }
}

// INTERPOLATE of two pixels in 8 bits: (T·a + P·(255−a) + 127) div 255 per RGB channel with a = P's alpha,
// alpha passing P through; x div 255 = (x + 1 + (x >> 8)) >> 8 for every x the sum can reach (≤ 65152).
inline std::uint64_t interpolate8(std::uint32_t t0, std::uint32_t t1, std::uint32_t p0, std::uint32_t p1) {
  using simd::u16x8;
  const u16x8 t = simd::widen_pair(t0, t1), p = simd::widen_pair(p0, p1);
#if defined(__clang__)
  const u16x8 a = __builtin_shufflevector(p, p, 3, 3, 3, 3, 7, 7, 7, 7);
#else
  const u16x8 a = __builtin_shuffle(p, u16x8{3, 3, 3, 3, 7, 7, 7, 7});
#endif
  const u16x8 x = t * a + p * (255 - a) + 127;
  const u16x8 q = (x + 1 + (x >> 8)) >> 8;
  const u16x8 alpha{0, 0, 0, 0xFFFF, 0, 0, 0, 0xFFFF};
  return simd::narrow_pair((q & ~alpha) | (p & alpha));
}

// shade_quad for FragmentProgram::eight_bit draws: the packed RGBA8 colours of the lanes of `mask`.
[[gnu::always_inline]] inline simd::u32x4 shade_quad8(const FragmentProgram& program, TriangleAttributes attr, int qx,
                                                      int qy, unsigned mask) {
  const QuadPlanes planes(attr, qx, qy);
  simd::u32x4 residual, metal;
  const UnitProgram& u0 = program.units[0];
  u0.sample8(*u0.texture, planes.coords(u0.plane), mask, residual);
  if (program.layout.unit_count == 1) return residual;
  const UnitProgram& u1 = program.units[1];
  u1.sample8(*u1.texture, planes.coords(u1.plane), mask, metal);
  std::uint64_t low = interpolate8(metal[0], metal[1], residual[0], residual[1]);
  std::uint64_t high = interpolate8(metal[2], metal[3], residual[2], residual[3]);
  return simd::u32x4{static_cast<std::uint32_t>(low), static_cast<std::uint32_t>(low >> 32),
                     static_cast<std::uint32_t>(high), static_cast<std::uint32_t>(high >> 32)};
}

// round_half_even(clamp(c)·255) of every lane, packed: GL's float → unorm8 conversion.
inline simd::u32x4 pack8(const QuadColour& c) {
  auto channel = [](f32x4 v) {
    return reinterpret_cast<simd::u32x4>(simd::round_to_int(simd::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return channel(c.r) | (channel(c.g) << 8) | (channel(c.b) << 16) | (channel(c.a) << 24);
}

inline void lane(const QuadColour& c, int k, float out[4]) {
  out[0] = c.r[k];
  out[1] = c.g[k];
  out[2] = c.b[k];
  out[3] = c.a[k];
}

}  // namespace urushi::raster
