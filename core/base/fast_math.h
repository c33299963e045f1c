// Elementary functions where a hot loop would otherwise call libm. The same arithmetic on every platform and
// library, which libm does not promise, and no branches on the argument.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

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
  float a = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) *
                z * t +
            t;
  if (upper) a += 0.25f * kPi;
  if (ay > ax) a = 0.5f * kPi - a;
  if (std::signbit(x)) a = kPi - a;
  if (x != x || y != y) return x + y;  // NaN
  return std::copysign(a, y);
}

// atan2_poly in each of four lanes (GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM64), the same
// operations in the same order as the scalar function, so the same bits: three angles of one lookup for the price
// of about one.
using FloatLanes = float __attribute__((vector_size(16)));
inline FloatLanes atan2_lanes(FloatLanes y, FloatLanes x) {
  using IntLanes = std::int32_t __attribute__((vector_size(16)));
  constexpr float kPi = std::numbers::pi_v<float>;
  auto bits = [](FloatLanes v) {
    IntLanes i;
    std::memcpy(&i, &v, sizeof i);
    return i;
  };
  auto floats = [](IntLanes i) {
    FloatLanes v;
    std::memcpy(&v, &i, sizeof v);
    return v;
  };
  const IntLanes sign = IntLanes{} + static_cast<std::int32_t>(0x80000000u);
  const FloatLanes ax = floats(bits(x) & ~sign), ay = floats(bits(y) & ~sign);
  const FloatLanes zero{};
  const FloatLanes lo = ax < ay ? ax : ay, hi = ax < ay ? ay : ax;
  const IntLanes upper = lo > 0.41421356f * hi;  // tan(π/8)
  const FloatLanes num = upper ? lo - hi : lo, den = upper ? lo + hi : hi;
  const FloatLanes t = den > zero ? num / den : num;  // 0/0 → 0
  const FloatLanes z = t * t;
  FloatLanes a = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) *
                     z * t +
                 t;
  a = upper ? a + 0.25f * kPi : a;
  a = ay > ax ? 0.5f * kPi - a : a;
  a = (bits(x) & sign) != 0 ? kPi - a : a;
  a = floats((bits(a) & ~sign) | (bits(y) & sign));  // copysign(a, y)
  const IntLanes nan = (x != x) | (y != y);
  return nan ? x + y : a;
}

// e^x per lane for −87 ≤ x ≤ 88, Cephes' expf: x = n ln 2 + r with |r| ≤ ln 2 / 2, e^r ≈ 1 + r + r²·P(r) with P
// its degree-5 minimax polynomial, 2^n put into the exponent's bits. Within 1 ulp of glibc's expf at every float
// of [−87, 0] and within 2 over [−87, 88] (tests/base), four lanes for the price of one call: a path's R, G, B
// through absorbing lacquer (Beer–Lambert), a BRDF table's log values. Outside, the ends' values: below −87,
// e^−87 ≈ 1.6e-38, not 0; NaN gives that too.
inline FloatLanes exp_lanes(FloatLanes x) {
  using IntLanes = std::int32_t __attribute__((vector_size(16)));
  x = x > -87.0f ? x : FloatLanes{} - 87.0f;
  x = x < 88.0f ? x : FloatLanes{} + 88.0f;
  const FloatLanes scaled = x * std::numbers::log2e_v<float> + 0.5f;
  IntLanes n = __builtin_convertvector(scaled, IntLanes);  // toward zero, then down to the floor
  n += __builtin_convertvector(n, FloatLanes) > scaled;  // a true comparison is −1
  const FloatLanes fn = __builtin_convertvector(n, FloatLanes);
  const FloatLanes r = x - fn * 0.693359375f + fn * 2.12194440e-4f;  // ln 2 in two parts: n ln 2 exact
  FloatLanes y = r * 1.9875691500e-4f + 1.3981999507e-3f;
  y = y * r + 8.3334519073e-3f;
  y = y * r + 4.1665795894e-2f;
  y = y * r + 1.6666665459e-1f;
  y = y * r + 5.0000001201e-1f;
  y = y * (r * r) + r + 1.0f;
  const IntLanes two_n = (n + 127) << 23;
  FloatLanes scale;
  std::memcpy(&scale, &two_n, sizeof scale);
  return y * scale;
}

}  // namespace urushi
