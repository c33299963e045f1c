#include "core/raster/sampler.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/raster/sampler.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace urushi::sampling {
namespace HWY_NAMESPACE {
namespace {

using simd::u32x4;

// Coordinates beyond ±2^30 texels cannot be addressed by 32-bit arithmetic; clamp them first (REPEAT
// coordinates that large have lost all sub-texel precision anyway).
constexpr float kCoordinateLimit = 1073741824.0f;

template <Wrap wrap>
i32x4 wrap_index(i32x4 i, int size) {
  if constexpr (wrap == Wrap::kRepeat) {
    if ((size & (size - 1)) == 0) return i & (size - 1);
    i32x4 m = i % size;
    return m + ((m < 0) & size);  // the mathematical modulo: negative coordinates repeat too
  } else {
    return simd::clamp(i, 0, size - 1);
  }
}

// The 8-bit channels of `packed` as floats, c · float(1/255): llvmpipe's unorm8 → float conversion
// (lp_build_unsigned_norm_to_float multiplies by the rounded reciprocal; it does not divide).
void unpack(u32x4 packed, QuadTexels& out) {
  const f32x4 scale = f32x4{} + (1.0f / 255.0f);
  // Through signed lanes (the channels are below 2^31): a signed conversion is one instruction, an unsigned
  // one a sequence of them before AVX-512. The same floats.
  const i32x4 bits = reinterpret_cast<i32x4>(packed);
  out.r = __builtin_convertvector(bits & 255, f32x4) * scale;
  out.g = __builtin_convertvector((bits >> 8) & 255, f32x4) * scale;
  out.b = __builtin_convertvector((bits >> 16) & 255, f32x4) * scale;
  out.a = __builtin_convertvector((bits >> 24) & 255, f32x4) * scale;
}

// The texel offsets and weights of bilinear filtering in one mip level, for every lane.
template <Wrap ws, Wrap wt>
struct BilinearTaps {
  BilinearTaps(const Texture::Level& level, const QuadCoords& q) {
    const float w = static_cast<float>(level.width) * 256.0f, h = static_cast<float>(level.height) * 256.0f;
    i32x4 qs = simd::round_to_int(simd::clamp(q.s * w, -kCoordinateLimit, kCoordinateLimit)) - 128;
    i32x4 qt = simd::round_to_int(simd::clamp(q.t * h, -kCoordinateLimit, kCoordinateLimit)) - 128;
    i32x4 i0 = qs >> 8, j0 = qt >> 8;
    const i32x4 x0 = wrap_index<ws>(i0, level.width), x1 = wrap_index<ws>(i0 + 1, level.width);
    const i32x4 row0 = wrap_index<wt>(j0, level.height) * level.width;
    const i32x4 row1 = wrap_index<wt>(j0 + 1, level.height) * level.width;
    // To memory once: the lanes are then read as scalars, which SSE2 cannot extract from a register cheaply.
    const i32x4 lanes[6] = {row0 + x0, row0 + x1, row1 + x0, row1 + x1, qs & 255, qt & 255};
    std::memcpy(values, lanes, sizeof values);
  }
  [[gnu::always_inline]] std::uint32_t filter(const std::uint32_t* texels, int k) const {
    return bilinear8(texels[values[0][k]], texels[values[1][k]], texels[values[2][k]], texels[values[3][k]],
                     static_cast<std::uint32_t>(values[4][k]), static_cast<std::uint32_t>(values[5][k]));
  }
  // Per lane: the offsets of texels (i0, j0), (i0+1, j0), (i0, j0+1), (i0+1, j0+1), then the weights a and b.
  alignas(16) std::int32_t values[6][4];
};

template <Wrap ws, Wrap wt>
i32x4 nearest_offsets(const Texture::Level& level, const QuadCoords& q) {
  const float w = static_cast<float>(level.width), h = static_cast<float>(level.height);
  i32x4 i = simd::floor_to_int(simd::clamp(q.s * w, -kCoordinateLimit, kCoordinateLimit));
  i32x4 j = simd::floor_to_int(simd::clamp(q.t * h, -kCoordinateLimit, kCoordinateLimit));
  return wrap_index<wt>(j, level.height) * level.width + wrap_index<ws>(i, level.width);
}

// Float bilinear: texel centres at half-integers, weights in float. Offsets and weights are found for the four
// lanes at once; each lane then filters its four texels as whole RGBA vectors (the same lerps, channel by
// channel, as a scalar loop would do, so the same bits).
template <Wrap ws, Wrap wt>
struct BilinearTapsF {
  BilinearTapsF(const Texture::Level& level, const QuadCoords& q) {
    const f32x4 zero{};
    const f32x4 su = q.s * static_cast<float>(level.width) - 0.5f, tv = q.t * static_cast<float>(level.height) - 0.5f;
    const f32x4 u = su == su ? simd::clamp(su, -kCoordinateLimit, kCoordinateLimit) : zero;  // NaN → 0
    const f32x4 v = tv == tv ? simd::clamp(tv, -kCoordinateLimit, kCoordinateLimit) : zero;
    const i32x4 i0 = simd::floor_to_int(u), j0 = simd::floor_to_int(v);
    const f32x4 a = u - __builtin_convertvector(i0, f32x4), b = v - __builtin_convertvector(j0, f32x4);
    const i32x4 x0 = wrap_index<ws>(i0, level.width), x1 = wrap_index<ws>(i0 + 1, level.width);
    const i32x4 row0 = wrap_index<wt>(j0, level.height) * level.width;
    const i32x4 row1 = wrap_index<wt>(j0 + 1, level.height) * level.width;
    const i32x4 lanes[4] = {row0 + x0, row0 + x1, row1 + x0, row1 + x1};
    std::memcpy(offsets, lanes, sizeof offsets);
    std::memcpy(weight_a, &a, sizeof weight_a);
    std::memcpy(weight_b, &b, sizeof weight_b);
  }
  f32x4 filter(const RgbaF* texels, int k) const {
    auto load = [&](int tap) {
      f32x4 p;
      std::memcpy(&p, &texels[offsets[tap][k]], sizeof p);
      return p;
    };
    const f32x4 p00 = load(0), p10 = load(1), p01 = load(2), p11 = load(3);
    const f32x4 r0 = p00 + (p10 - p00) * weight_a[k], r1 = p01 + (p11 - p01) * weight_a[k];
    return r0 + (r1 - r0) * weight_b[k];
  }
  alignas(16) std::int32_t offsets[4][4];
  alignas(16) float weight_a[4], weight_b[4];
};

void set_lane(QuadTexels& out, int k, const RgbaF& c) {
  out.r[k] = c.r;
  out.g[k] = c.g;
  out.b[k] = c.b;
  out.a[k] = c.a;
}

// The two mip levels to blend and the weight of the upper one, for trilinear filtering.
struct MipChoice {
  int lower = 0, upper = 0;
  float weight = 0.0f;
};

[[gnu::always_inline]] inline MipChoice choose_levels(const Texture& texture, const QuadCoords& q) {
  MipChoice m;
  float lambda = level_of_detail(q, texture.width(), texture.height());
  if (!(lambda > 0.0f)) return m;  // magnification: level 0, bilinear
  const float max_level = static_cast<float>(texture.level_count() - 1);
  lambda = lambda < max_level ? lambda : max_level;
  m.lower = static_cast<int>(lambda);  // floor, as λ > 0 (std::floor is a library call before SSE4.1)
  m.upper = std::min(m.lower + 1, texture.level_count() - 1);
  m.weight = lambda - static_cast<float>(m.lower);
  return m;
}

// RGBA8 textures: the filtered texels of the lanes of `mask`, packed.
template <Filter filter, Wrap ws, Wrap wt>
[[gnu::always_inline]] inline void sample_quad8(const Texture& texture, const QuadCoords& q, unsigned mask,
                                                u32x4& packed) {
  const Texture::Level& base = texture.level(0);
  if constexpr (filter == Filter::kNearest) {
    // Every lane's offset is wrapped or clamped into the level, so all four are read, without branches.
    (void)mask;
    alignas(16) std::int32_t offsets[4];
    const i32x4 lanes = nearest_offsets<ws, wt>(base, q);
    std::memcpy(offsets, &lanes, sizeof offsets);
    const std::uint32_t* texels = base.texels8.data();
    packed = u32x4{texels[offsets[0]], texels[offsets[1]], texels[offsets[2]], texels[offsets[3]]};
  } else {
    packed = u32x4{};
    MipChoice mip;
    if constexpr (filter == Filter::kLinearMipmapLinear) mip = choose_levels(texture, q);
    const Texture::Level& l0 = texture.level(mip.lower);
    const BilinearTaps<ws, wt> taps0(l0, q);
    // The weight of the upper level is quantised to 1/256 like the bilinear weights.
    const std::uint32_t weight = static_cast<std::uint32_t>(mip.weight * 256.0f);
    if (weight == 0) {
      for (int k = 0; k < 4; ++k)
        if (mask & (1u << k)) packed[k] = taps0.filter(l0.texels8.data(), k);
    } else {
      const Texture::Level& l1 = texture.level(mip.upper);
      const BilinearTaps<ws, wt> taps1(l1, q);
      for (int k = 0; k < 4; ++k)
        if (mask & (1u << k))
          packed[k] = lerp8(taps0.filter(l0.texels8.data(), k), taps1.filter(l1.texels8.data(), k), weight);
    }
  }
}

template <Filter filter, Wrap ws, Wrap wt, Texture::Format format>
[[gnu::always_inline]] inline void sample_quad(const Texture& texture, const QuadCoords& q, unsigned mask,
                                               QuadTexels& out) {
  const Texture::Level& base = texture.level(0);
  if constexpr (format == Texture::Format::kRgba8) {
    u32x4 packed;
    sample_quad8<filter, ws, wt>(texture, q, mask, packed);
    unpack(packed, out);
  } else {
    if constexpr (filter == Filter::kNearest) {
      i32x4 offsets = nearest_offsets<ws, wt>(base, q);
      for (int k = 0; k < 4; ++k)
        if (mask & (1u << k)) set_lane(out, k, base.texelsf[static_cast<std::size_t>(offsets[k])]);
    } else {
      MipChoice mip;
      if constexpr (filter == Filter::kLinearMipmapLinear) mip = choose_levels(texture, q);
      const Texture::Level& l0 = texture.level(mip.lower);
      const BilinearTapsF<ws, wt> taps0(l0, q);
      f32x4 px[4];
      for (int k = 0; k < 4; ++k) px[k] = taps0.filter(l0.texelsf.data(), k);
      if (mip.weight != 0.0f) {
        const Texture::Level& l1 = texture.level(mip.upper);
        const BilinearTapsF<ws, wt> taps1(l1, q);
        for (int k = 0; k < 4; ++k) px[k] += (taps1.filter(l1.texelsf.data(), k) - px[k]) * mip.weight;
      }
      // Lanes outside `mask` are filtered too (their offsets are wrapped or clamped, so in range) and ignored.
      (void)mask;
      simd::transpose4(px[0], px[1], px[2], px[3]);
      out.r = px[0];
      out.g = px[1];
      out.b = px[2];
      out.a = px[3];
    }
  }
}

template <Wrap ws, Wrap wt>
[[gnu::always_inline]] inline void sample_pair_bilinear(const Texture& ta, const Texture& tb, const QuadCoords& q,
                                                        QuadTexels& a, QuadTexels& b) {
  const Texture::Level &la = ta.level(0), &lb = tb.level(0);
  const BilinearTapsF<ws, wt> taps(la, q);  // the same for lb: same size, same coordinates
  f32x4 pa[4], pb[4];
  for (int k = 0; k < 4; ++k) {
    pa[k] = taps.filter(la.texelsf.data(), k);
    pb[k] = taps.filter(lb.texelsf.data(), k);
  }
  simd::transpose4(pa[0], pa[1], pa[2], pa[3]);
  simd::transpose4(pb[0], pb[1], pb[2], pb[3]);
  a = {pa[0], pa[1], pa[2], pa[3]};
  b = {pb[0], pb[1], pb[2], pb[3]};
}

// The samplers, compiled once per target (core/base/simd_targets.h): three-operand VEX forms, a 32-bit lane
// multiply for the row offsets and in-register lane extraction where the target has them, but the same integer
// and float operations in the same order (nothing is contracted into a multiply-add), so the same bits, which
// Determinism.WideVectorsGiveTheSamePicture checks.
struct Kernels {
  template <Filter f, Wrap ws, Wrap wt>
  static void quad8(const Texture& t, const QuadCoords& q, unsigned mask, u32x4& out) {
    sample_quad8<f, ws, wt>(t, q, mask, out);
  }
  template <Filter f, Wrap ws, Wrap wt, Texture::Format format>
  static void quad(const Texture& t, const QuadCoords& q, unsigned mask, QuadTexels& out) {
    sample_quad<f, ws, wt, format>(t, q, mask, out);
  }
  template <Wrap ws, Wrap wt>
  static void pair(const Texture& ta, const Texture& tb, const QuadCoords& q, QuadTexels& a, QuadTexels& b) {
    sample_pair_bilinear<ws, wt>(ta, tb, q, a, b);
  }
};

template <class Family, Filter f>
SampleQuad8Fn by_wrap8(Wrap ws, Wrap wt) {
  if (ws == Wrap::kRepeat)
    return wt == Wrap::kRepeat ? &Family::template quad8<f, Wrap::kRepeat, Wrap::kRepeat>
                               : &Family::template quad8<f, Wrap::kRepeat, Wrap::kClampToEdge>;
  return wt == Wrap::kRepeat ? &Family::template quad8<f, Wrap::kClampToEdge, Wrap::kRepeat>
                             : &Family::template quad8<f, Wrap::kClampToEdge, Wrap::kClampToEdge>;
}

template <class Family, Filter f, Wrap ws, Wrap wt>
SampleQuadFn by_format(Texture::Format format) {
  return format == Texture::Format::kRgba8 ? &Family::template quad<f, ws, wt, Texture::Format::kRgba8>
                                           : &Family::template quad<f, ws, wt, Texture::Format::kRgbaF>;
}

template <class Family, Filter f>
SampleQuadFn by_wrap(Texture::Format format, Wrap ws, Wrap wt) {
  if (ws == Wrap::kRepeat) {
    return wt == Wrap::kRepeat ? by_format<Family, f, Wrap::kRepeat, Wrap::kRepeat>(format)
                               : by_format<Family, f, Wrap::kRepeat, Wrap::kClampToEdge>(format);
  }
  return wt == Wrap::kRepeat ? by_format<Family, f, Wrap::kClampToEdge, Wrap::kRepeat>(format)
                             : by_format<Family, f, Wrap::kClampToEdge, Wrap::kClampToEdge>(format);
}

template <class Family>
SampleQuad8Fn sampler8(Filter filter, Wrap wrap_s, Wrap wrap_t) {
  switch (filter) {
    case Filter::kNearest:
      return by_wrap8<Family, Filter::kNearest>(wrap_s, wrap_t);
    case Filter::kLinear:
      return by_wrap8<Family, Filter::kLinear>(wrap_s, wrap_t);
    case Filter::kLinearMipmapLinear:
      return by_wrap8<Family, Filter::kLinearMipmapLinear>(wrap_s, wrap_t);
  }
  return nullptr;
}

template <class Family>
SampleQuadFn sampler(Texture::Format format, Filter filter, Wrap wrap_s, Wrap wrap_t) {
  switch (filter) {
    case Filter::kNearest:
      return by_wrap<Family, Filter::kNearest>(format, wrap_s, wrap_t);
    case Filter::kLinear:
      return by_wrap<Family, Filter::kLinear>(format, wrap_s, wrap_t);
    case Filter::kLinearMipmapLinear:
      return by_wrap<Family, Filter::kLinearMipmapLinear>(format, wrap_s, wrap_t);
  }
  return nullptr;
}

template <class Family>
SamplePairFn pair_sampler(Wrap wrap_s, Wrap wrap_t) {
  if (wrap_s == Wrap::kRepeat)
    return wrap_t == Wrap::kRepeat ? &Family::template pair<Wrap::kRepeat, Wrap::kRepeat>
                                   : &Family::template pair<Wrap::kRepeat, Wrap::kClampToEdge>;
  return wrap_t == Wrap::kRepeat ? &Family::template pair<Wrap::kClampToEdge, Wrap::kRepeat>
                                 : &Family::template pair<Wrap::kClampToEdge, Wrap::kClampToEdge>;
}

}  // namespace

SampleQuad8Fn SelectSampler8(Filter filter, Wrap wrap_s, Wrap wrap_t) {
  return sampler8<Kernels>(filter, wrap_s, wrap_t);
}
SampleQuadFn SelectSampler(Texture::Format format, Filter filter, Wrap wrap_s, Wrap wrap_t) {
  return sampler<Kernels>(format, filter, wrap_s, wrap_t);
}
SamplePairFn SelectPairSampler(Wrap wrap_s, Wrap wrap_t) {
  return pair_sampler<Kernels>(wrap_s, wrap_t);
}

}  // namespace HWY_NAMESPACE
}  // namespace urushi::sampling
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace urushi::sampling {

HWY_EXPORT(SelectSampler8);
HWY_EXPORT(SelectSampler);
HWY_EXPORT(SelectPairSampler);

SampleQuad8Fn select_sampler8(const Texture& texture, Filter filter, Wrap wrap_s, Wrap wrap_t) {
  if (texture.format() != Texture::Format::kRgba8) return nullptr;
  if (filter == Filter::kLinearMipmapLinear && texture.level_count() == 1) filter = Filter::kLinear;
  return HWY_DYNAMIC_DISPATCH(SelectSampler8)(filter, wrap_s, wrap_t);
}

SamplePairFn select_pair_sampler(const Texture& a, const Texture& b, Filter filter, Wrap wrap_s, Wrap wrap_t) {
  const bool linear = filter == Filter::kLinear ||
                      (filter == Filter::kLinearMipmapLinear && a.level_count() == 1 && b.level_count() == 1);
  if (!linear || a.format() != Texture::Format::kRgbaF || b.format() != Texture::Format::kRgbaF ||
      a.width() != b.width() || a.height() != b.height())
    return nullptr;
  return HWY_DYNAMIC_DISPATCH(SelectPairSampler)(wrap_s, wrap_t);
}

SampleQuadFn select_sampler(const Texture& texture, Filter filter, Wrap wrap_s, Wrap wrap_t) {
  // Without a mip chain, trilinear filtering is bilinear (GL would call the texture incomplete; we are kinder).
  if (filter == Filter::kLinearMipmapLinear && texture.level_count() == 1) filter = Filter::kLinear;
  return HWY_DYNAMIC_DISPATCH(SelectSampler)(texture.format(), filter, wrap_s, wrap_t);
}

}  // namespace urushi::sampling
#endif
