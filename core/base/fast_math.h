// Elementary functions where a hot loop would otherwise call libm. The same arithmetic on every platform and
// library, which libm does not promise, and no branches on the argument.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

#include "core/base/simd.h"

namespace urushi {

// atan2(y, x) within 3e-7 radians, about an ulp of π (tests/base), for the BRDF table's coordinates, which
// take three per lookup: glibc's atan2f costs about as much as the rest of the lookup. The octant folds the
// ratio into [0, 1], and one division either gives min/max or, above tan(π/8), (min − max)/(min + max) =
// tan(atan(min/max) − π/4), so that Cephes' atanf polynomial for |t| ≤ tan(π/8) applies. atan2(±0, x) is ±0
// or ±π like std::atan2; atan2(0, 0) is 0; NaN in gives NaN out.
inline float atan2_poly(float y, float x) {
  constexpr float kPi = std::numbers::pi_v<float>;
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float lo = ax < ay ? ax : ay, hi = ax < ay ? ay : ax;
  const bool upper = lo > 0.41421356f * hi;  // tan(π/8)
  const float num = upper ? lo - hi : lo, den = upper ? lo + hi : hi;
  const float t = den > 0.0f ? num / den : num;  // 0/0 → 0
  const float z = t * t;
  float a = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z * t + t;
  if (upper) a += 0.25f * kPi;
  if (ay > ax) a = 0.5f * kPi - a;
  if (std::signbit(x)) a = kPi - a;
  if (x != x || y != y) return x + y;  // NaN
  return std::copysign(a, y);
}

// atan2_poly in each of four lanes (core/base/simd.h), the same
// operations in the same order as the scalar function, so the same bits: three angles of one lookup for the price
// of about one.
inline simd::f32x4 atan2_lanes(simd::f32x4 y, simd::f32x4 x) {
  constexpr float kPi = std::numbers::pi_v<float>;
  auto bits = [](simd::f32x4 v) {
    simd::i32x4 i;
    std::memcpy(&i, &v, sizeof i);
    return i;
  };
  auto floats = [](simd::i32x4 i) {
    simd::f32x4 v;
    std::memcpy(&v, &i, sizeof v);
    return v;
  };
  const simd::i32x4 sign = simd::i32x4{} + static_cast<std::int32_t>(0x80000000u);
  const simd::f32x4 ax = floats(bits(x) & ~sign), ay = floats(bits(y) & ~sign);
  const simd::f32x4 zero{};
  const simd::f32x4 lo = ax < ay ? ax : ay, hi = ax < ay ? ay : ax;
  const simd::i32x4 upper = lo > 0.41421356f * hi;  // tan(π/8)
  const simd::f32x4 num = upper ? lo - hi : lo, den = upper ? lo + hi : hi;
  const simd::f32x4 t = den > zero ? num / den : num;  // 0/0 → 0
  const simd::f32x4 z = t * t;
  simd::f32x4 a =
      (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z * t + t;
  a = upper ? a + 0.25f * kPi : a;
  a = ay > ax ? 0.5f * kPi - a : a;
  a = (bits(x) & sign) != 0 ? kPi - a : a;
  a = floats((bits(a) & ~sign) | (bits(y) & sign));  // copysign(a, y)
  const simd::i32x4 nan = (x != x) | (y != y);
  return nan ? x + y : a;
}

// e^x per lane for −87 ≤ x ≤ 88, Cephes' expf: x = n ln 2 + r with |r| ≤ ln 2 / 2, e^r ≈ 1 + r + r²·P(r) with P
// its degree-5 minimax polynomial, 2^n put into the exponent's bits. Within 1 ulp of glibc's expf at every float
// of [−87, 0] and within 2 over [−87, 88] (tests/base), four lanes for the price of one call: a path's R, G, B
// through absorbing lacquer (Beer–Lambert), a BRDF table's log values. Outside, the ends' values: below −87,
// e^−87 ≈ 1.6e-38, not 0; NaN gives that too.
inline simd::f32x4 exp_lanes(simd::f32x4 x) {
  x = x > -87.0f ? x : simd::f32x4{} - 87.0f;
  x = x < 88.0f ? x : simd::f32x4{} + 88.0f;
  const simd::f32x4 scaled = x * std::numbers::log2e_v<float> + 0.5f;
  simd::i32x4 n = __builtin_convertvector(scaled, simd::i32x4);  // toward zero, then down to the floor
  n += __builtin_convertvector(n, simd::f32x4) > scaled;         // a true comparison is −1
  const simd::f32x4 fn = __builtin_convertvector(n, simd::f32x4);
  const simd::f32x4 r = x - fn * 0.693359375f + fn * 2.12194440e-4f;  // ln 2 in two parts: n ln 2 exact
  simd::f32x4 y = r * 1.9875691500e-4f + 1.3981999507e-3f;
  y = y * r + 8.3334519073e-3f;
  y = y * r + 4.1665795894e-2f;
  y = y * r + 1.6666665459e-1f;
  y = y * r + 5.0000001201e-1f;
  y = y * (r * r) + r + 1.0f;
  const simd::i32x4 two_n = (n + 127) << 23;
  simd::f32x4 scale;
  std::memcpy(&scale, &two_n, sizeof scale);
  return y * scale;
}

}  // namespace urushi
