// Four-lane vectors, the one home of urushi's vector types: a 2×2 quad of the fragment stage, four boxes of the
// BVH, three table axes, four flakes or rays. 128-bit SIMD is part of every target urushi runs on (SSE2 is
// baseline x86-64, NEON is baseline ARM64), so these GCC/Clang vector types need no runtime dispatch and no
// -march flag: the same binary is fast on any kiosk. Kernels that gain from later instruction sets compile
// this same code once per target instead (simd_targets.h), where it takes their encodings. The few operations
// the vector extensions cannot express with the rounding GL needs (float → int, round half to even) use the
// baseline instruction of each architecture, with a scalar fallback for anything else.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__ARM_NEON)
#include <arm_neon.h>
#endif

namespace urushi::simd {

using f32x4 = float __attribute__((vector_size(16)));
using i32x4 = std::int32_t __attribute__((vector_size(16)));
using u32x4 = std::uint32_t __attribute__((vector_size(16)));
using u16x8 = std::uint16_t __attribute__((vector_size(16)));
using u8x8 = std::uint8_t __attribute__((vector_size(8)));

// round_half_even(x) per lane, as lrint() in the default rounding mode. |x| must be below 2^31.
inline i32x4 round_to_int(f32x4 x) {
#if defined(__SSE2__)
  return reinterpret_cast<i32x4>(_mm_cvtps_epi32(reinterpret_cast<__m128>(x)));
#elif defined(__ARM_NEON)
  return vcvtnq_s32_f32(x);
#else
  return i32x4{static_cast<std::int32_t>(std::lrint(x[0])), static_cast<std::int32_t>(std::lrint(x[1])),
               static_cast<std::int32_t>(std::lrint(x[2])), static_cast<std::int32_t>(std::lrint(x[3]))};
#endif
}

// floor(x) per lane, as an integer. |x| must be below 2^31.
inline i32x4 floor_to_int(f32x4 x) {
  i32x4 truncated = __builtin_convertvector(x, i32x4);
  f32x4 back = __builtin_convertvector(truncated, f32x4);
  return truncated + (back > x);  // a true comparison is −1 in every bit
}

// Clamps to [lo, hi]; NaN becomes lo (the comparisons are false for NaN).
inline f32x4 clamp(f32x4 x, float lo, float hi) {
  f32x4 l = f32x4{} + lo, h = f32x4{} + hi;
  f32x4 up = x > l ? x : l;
  return up < h ? up : h;
}

inline i32x4 clamp(i32x4 x, std::int32_t lo, std::int32_t hi) {
  i32x4 l = i32x4{} + lo, h = i32x4{} + hi;
  i32x4 up = x > l ? x : l;
  return up < h ? up : h;
}

// The 4×4 matrix held in four row vectors, transposed in place (SSE's unpack/movelh pattern, NEON's zip).
inline void transpose4(f32x4& a, f32x4& b, f32x4& c, f32x4& d) {
#if defined(__clang__)
  const f32x4 t0 = __builtin_shufflevector(a, b, 0, 4, 1, 5), t1 = __builtin_shufflevector(a, b, 2, 6, 3, 7);
  const f32x4 t2 = __builtin_shufflevector(c, d, 0, 4, 1, 5), t3 = __builtin_shufflevector(c, d, 2, 6, 3, 7);
  a = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  b = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  c = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  d = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
#else
  const f32x4 t0 = __builtin_shuffle(a, b, i32x4{0, 4, 1, 5}), t1 = __builtin_shuffle(a, b, i32x4{2, 6, 3, 7});
  const f32x4 t2 = __builtin_shuffle(c, d, i32x4{0, 4, 1, 5}), t3 = __builtin_shuffle(c, d, i32x4{2, 6, 3, 7});
  a = __builtin_shuffle(t0, t2, i32x4{0, 1, 4, 5});
  b = __builtin_shuffle(t0, t2, i32x4{2, 3, 6, 7});
  c = __builtin_shuffle(t1, t3, i32x4{0, 1, 4, 5});
  d = __builtin_shuffle(t1, t3, i32x4{2, 3, 6, 7});
#endif
}

// √x per lane, correctly rounded as std::sqrt is: the same bits.
inline f32x4 sqrt(f32x4 x) {
#if defined(__SSE2__)
  return reinterpret_cast<f32x4>(_mm_sqrt_ps(reinterpret_cast<__m128>(x)));
#elif defined(__ARM_NEON)
  return reinterpret_cast<f32x4>(vsqrtq_f32(reinterpret_cast<float32x4_t>(x)));
#else
  return f32x4{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}

// Whether any lane of a comparison result (0 or all ones per lane) is set.
inline bool any(i32x4 mask) {
#if defined(__SSE2__)
  return _mm_movemask_epi8(reinterpret_cast<__m128i>(mask)) != 0;
#elif defined(__ARM_NEON)
  return vmaxvq_u32(reinterpret_cast<uint32x4_t>(mask)) != 0;
#else
  return (mask[0] | mask[1] | mask[2] | mask[3]) != 0;
#endif
}

// The lanes of a comparison result (0 or all ones per lane) as the bits 0–3 of an int.
inline int lane_bits(i32x4 mask) {
#if defined(__SSE2__)
  return _mm_movemask_ps(reinterpret_cast<__m128>(mask));
#else
  return (mask[0] & 1) | (mask[1] & 2) | (mask[2] & 4) | (mask[3] & 8);
#endif
}

// Two RGBA8 texels widened to 16-bit lanes: [a.r a.g a.b a.a b.r b.g b.b b.a].
inline u16x8 widen_pair(std::uint32_t a, std::uint32_t b) {
#if defined(__SSE2__)
  __m128i v = _mm_unpacklo_epi32(_mm_cvtsi32_si128(static_cast<int>(a)), _mm_cvtsi32_si128(static_cast<int>(b)));
  return reinterpret_cast<u16x8>(_mm_unpacklo_epi8(v, _mm_setzero_si128()));
#elif defined(__ARM_NEON)
  return vmovl_u8(vcreate_u8(std::uint64_t{a} | (std::uint64_t{b} << 32)));
#else
  std::uint64_t both = std::uint64_t{a} | (std::uint64_t{b} << 32);
  u8x8 bytes;
  std::memcpy(&bytes, &both, sizeof bytes);
  return __builtin_convertvector(bytes, u16x8);
#endif
}

// Lanes 0–3 (each at most 255) packed back into one RGBA8 texel.
inline std::uint32_t narrow_low4(u16x8 v) {
#if defined(__SSE2__)
  __m128i i = reinterpret_cast<__m128i>(v);
  return static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(i, i)));
#elif defined(__ARM_NEON)
  return vget_lane_u32(vreinterpret_u32_u8(vmovn_u16(v)), 0);
#else
  return std::uint32_t{v[0]} | (std::uint32_t{v[1]} << 8) | (std::uint32_t{v[2]} << 16) | (std::uint32_t{v[3]} << 24);
#endif
}

// All eight lanes (each at most 255) packed into two RGBA8 texels, lanes 0–3 in the low word.
inline std::uint64_t narrow_pair(u16x8 v) {
#if defined(__SSE2__)
  __m128i i = reinterpret_cast<__m128i>(v);
  return static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_packus_epi16(i, i)));
#elif defined(__ARM_NEON)
  return vget_lane_u64(vreinterpret_u64_u8(vmovn_u16(v)), 0);
#else
  std::uint64_t out = 0;
  for (int i = 0; i < 8; ++i) out |= std::uint64_t{v[i]} << (8 * i);
  return out;
#endif
}

// Swaps the two 64-bit halves.
inline u16x8 swap_halves(u16x8 v) {
#if defined(__clang__)
  return __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3);
#else
  return __builtin_shuffle(v, u16x8{4, 5, 6, 7, 0, 1, 2, 3});
#endif
}

}  // namespace urushi::simd
