#include "core/raster/shadow_sampler.h"

#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/raster/shadow_sampler.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace urushi::sampling {
namespace HWY_NAMESPACE {
namespace {

constexpr float kCoordinateLimit = 1073741824.0f;  // as sampler.cpp: 32-bit texel arithmetic

template <Wrap wrap>
i32x4 wrap_index(i32x4 i, int size) {
  if constexpr (wrap == Wrap::kRepeat) {
    if ((size & (size - 1)) == 0) return i & (size - 1);
    i32x4 m = i % size;
    return m + ((m < 0) & size);
  } else {
    return simd::clamp(i, 0, size - 1);
  }
}

// 1 where the comparison holds (ordered: a NaN fails it), else 0; kNone passes the depth through.
template <ShadowCompare compare>
f32x4 compared(f32x4 r, f32x4 depth) {
  const f32x4 one = f32x4{} + 1.0f, zero{};
  if constexpr (compare == ShadowCompare::kLequal) return r <= depth ? one : zero;
  if constexpr (compare == ShadowCompare::kGequal) return r >= depth ? one : zero;
  return depth;
}

template <Wrap wrap>
f32x4 linear_coordinate(f32x4 s, int size) {
  const f32x4 length = f32x4{} + static_cast<float>(size);
  f32x4 u = s * length;
  u = u == u ? simd::clamp(u, -kCoordinateLimit, kCoordinateLimit) : f32x4{};  // NaN → 0
  if constexpr (wrap == Wrap::kClampToEdge) {
    // gallivm's CLAMP_TO_EDGE: min(s·W, W) − ½, then max(·, 0); the upper index is clamped afterwards.
    u = u < length ? u : length;
    u = u - 0.5f;
    return u > 0.0f ? u : f32x4{};
  } else {
    return u - 0.5f;
  }
}

template <Filter filter, Wrap ws, Wrap wt, ShadowCompare compare>
void shadow_quad(const Texture& texture, const QuadCoords& q, f32x4 r, unsigned mask, QuadTexels& out) {
  (void)mask;  // every lane is computed: the arithmetic is 4 lanes wide anyway
  const Texture::Level& level = texture.level(0);
  const float* depth = level.depth.data();
  const f32x4 one = f32x4{} + 1.0f;
  f32x4 l;
  if constexpr (filter == Filter::kNearest) {
    const float w = static_cast<float>(level.width), h = static_cast<float>(level.height);
    const i32x4 i = simd::floor_to_int(simd::clamp(q.s * w, -kCoordinateLimit, kCoordinateLimit));
    const i32x4 j = simd::floor_to_int(simd::clamp(q.t * h, -kCoordinateLimit, kCoordinateLimit));
    const i32x4 offset = wrap_index<wt>(j, level.height) * level.width + wrap_index<ws>(i, level.width);
    f32x4 d;
    for (int k = 0; k < 4; ++k) d[k] = depth[offset[k]];
    l = compared<compare>(r, d);
  } else {
    const f32x4 u = linear_coordinate<ws>(q.s, level.width), v = linear_coordinate<wt>(q.t, level.height);
    const i32x4 i0 = simd::floor_to_int(u), j0 = simd::floor_to_int(v);
    const f32x4 a = u - __builtin_convertvector(i0, f32x4), b = v - __builtin_convertvector(j0, f32x4);
    const i32x4 x0 = wrap_index<ws>(i0, level.width), x1 = wrap_index<ws>(i0 + 1, level.width);
    const i32x4 row0 = wrap_index<wt>(j0, level.height) * level.width;
    const i32x4 row1 = wrap_index<wt>(j0 + 1, level.height) * level.width;
    f32x4 d00, d10, d01, d11;
    for (int k = 0; k < 4; ++k) {
      d00[k] = depth[row0[k] + x0[k]];
      d10[k] = depth[row0[k] + x1[k]];
      d01[k] = depth[row1[k] + x0[k]];
      d11[k] = depth[row1[k] + x1[k]];
    }
    if constexpr (compare == ShadowCompare::kNone) {
      const f32x4 r0 = d00 + (d10 - d00) * a, r1 = d01 + (d11 - d01) * a;
      l = r0 + (r1 - r0) * b;
    } else {
      // lp_build_masklerp: the weights of the texels that pass, summed (not a lerp of 0s and 1s, whose
      // rounding differs), then lp_build_lerp of the rows.
      const f32x4 zero{}, not_a = one - a;
      const f32x4 row_0 =
          (compared<compare>(r, d00) > 0.0f ? not_a : zero) + (compared<compare>(r, d10) > 0.0f ? a : zero);
      const f32x4 row_1 =
          (compared<compare>(r, d01) > 0.0f ? not_a : zero) + (compared<compare>(r, d11) > 0.0f ? a : zero);
      l = row_0 + (row_1 - row_0) * b;
    }
  }
  out = {l, l, l, one};
}

template <Filter f, Wrap ws, Wrap wt>
SampleShadowFn by_compare(ShadowCompare compare) {
  switch (compare) {
    case ShadowCompare::kLequal:
      return &shadow_quad<f, ws, wt, ShadowCompare::kLequal>;
    case ShadowCompare::kGequal:
      return &shadow_quad<f, ws, wt, ShadowCompare::kGequal>;
    case ShadowCompare::kNone:
      break;
  }
  return &shadow_quad<f, ws, wt, ShadowCompare::kNone>;
}

template <Filter f>
SampleShadowFn by_wrap(Wrap ws, Wrap wt, ShadowCompare compare) {
  if (ws == Wrap::kRepeat)
    return wt == Wrap::kRepeat ? by_compare<f, Wrap::kRepeat, Wrap::kRepeat>(compare)
                               : by_compare<f, Wrap::kRepeat, Wrap::kClampToEdge>(compare);
  return wt == Wrap::kRepeat ? by_compare<f, Wrap::kClampToEdge, Wrap::kRepeat>(compare)
                             : by_compare<f, Wrap::kClampToEdge, Wrap::kClampToEdge>(compare);
}

}  // namespace

SampleShadowFn SelectShadowSampler(Filter filter, Wrap wrap_s, Wrap wrap_t, ShadowCompare compare) {
  return filter == Filter::kNearest ? by_wrap<Filter::kNearest>(wrap_s, wrap_t, compare)
                                    : by_wrap<Filter::kLinear>(wrap_s, wrap_t, compare);
}

}  // namespace HWY_NAMESPACE
}  // namespace urushi::sampling
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace urushi::sampling {

HWY_EXPORT(SelectShadowSampler);

SampleShadowFn select_shadow_sampler(Filter filter, Wrap wrap_s, Wrap wrap_t, ShadowCompare compare) {
  return HWY_DYNAMIC_DISPATCH(SelectShadowSampler)(filter, wrap_s, wrap_t, compare);
}

}  // namespace urushi::sampling
#endif
