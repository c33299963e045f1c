// Elementary functions where a hot loop would otherwise call libm. The same arithmetic on every platform and
// library, which libm does not promise, and no branches on the argument.
#pragma once

#include <cmath>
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

}  // namespace urushi
