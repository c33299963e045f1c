#include "core/nashiji/superellipsoid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

namespace urushi {
namespace {

// The iteration stops where N ≤ 1 + kGaugeTolerance, i.e. on the flake dilated by 2e-6 of its size: a few
// float ulps of N, so float noise cannot keep it from stopping, and far below anything a pixel resolves.
// The last Newton step then refines t quadratically.
constexpr float kGaugeTolerance = 2e-6f;
// Newton converges in a handful of steps (g is close to piecewise linear for small exponents, and Newton
// follows the pieces); only rays grazing the surface within the tolerance converge linearly, halving the
// distance to the double root each step, so 48 steps cover any start in the bracket.
constexpr int kMaxNewtonSteps = 48;

struct PNormExponent {
  float p_minus_1, inv_p;
  int squarings;      // the largest m with 2^m ≤ p − 1 (from its exponent bits), or −1 for p − 1 < 1
  int integer_power;  // p − 1 when it is a whole number up to 64 (e = 1, 0.5, 0.2, 0.1, 0.05…), else −1
  bool quadratic;     // p = 2 (e = 1): the root is a square root
  explicit PNormExponent(float e)
      : p_minus_1(2.0f / e - 1.0f),
        inv_p(0.5f * e),
        squarings(p_minus_1 >= 1.0f ? static_cast<int>(std::bit_cast<std::uint32_t>(p_minus_1) >> 23) - 127 : -1),
        integer_power(p_minus_1 <= 64.0f && p_minus_1 == std::floor(p_minus_1) ? static_cast<int>(p_minus_1) : -1),
        quadratic(e == 1.0f) {}
};

// x^n by squaring and multiplying (at most 12 products for n ≤ 64): a few times cheaper than powf.
float integer_power(float x, int n) {
  float result = 1.0f;
  for (; n > 0; n >>= 1, x *= x) {
    if (n & 1) result *= x;
  }
  return result;
}

struct PNorm {
  float value;
  float d_dx, d_dy;  // its partial derivatives
};

// ‖(x, y)‖_p = big·q with q = (1 + ratio^p)^(1/p), ratio = small/big ≤ 1: the power underflows harmlessly to
// 0 and nothing overflows. The partials are sign·(|x|/‖·‖)^(p−1), again powers of ratios ≤ 1, which stay
// finite at x = 0 (0^(p−1) = 0 for p > 1), where the textbook |x|^(p−1)·‖·‖^(1−p) is 0·∞ once the powers
// underflow; (big/‖·‖)^(p−1) = q^(1−p) = q/(1 + ratio^p) costs no further power.
PNorm p_norm(float x, float y, PNormExponent e) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const bool x_big = ax >= ay;
  const float big = x_big ? ax : ay, small = x_big ? ay : ax;
  if (big == 0.0f) return {0.0f, 0.0f, 0.0f};
  const float ratio = small / big;
  // Where ratio^(p−1) < 2^−24, the smaller slope is below float rounding of the larger one, and 1 + ratio^p
  // rounds to 1, so the norm is `big` exactly: for small exponents, away from the rounded edges, no power is
  // taken. ratio^(2^m) ≥ ratio^(p−1) bounds the power with m multiplications.
  float bound = ratio;
  for (int i = 0; i < e.squarings; ++i) bound *= bound;
  if (e.squarings >= 0 && bound < 0x1p-24f) {
    return {big, x_big ? std::copysign(1.0f, x) : 0.0f, x_big ? 0.0f : std::copysign(1.0f, y)};
  }
  const float ratio_pm1 = e.integer_power >= 0 ? integer_power(ratio, e.integer_power) : std::pow(ratio, e.p_minus_1);
  const float sum = 1.0f + ratio_pm1 * ratio;
  const float q = e.quadratic ? std::sqrt(sum) : std::pow(sum, e.inv_p);
  const float w_big = q / sum, w_small = ratio_pm1 * w_big;
  const float wx = x_big ? w_big : w_small, wy = x_big ? w_small : w_big;
  // On an axis, the middle of the subgradient: for p = 1 (e = 2, where the flake has vertices) 0^(p−1) is 1.
  return {big * q, x == 0.0f ? 0.0f : std::copysign(wx, x), y == 0.0f ? 0.0f : std::copysign(wy, y)};
}

struct Exponents {
  PNormExponent outline, profile;  // p2 = 2/e2 in the platelet's plane, p1 = 2/e1 across it
  explicit Exponents(FlakeShape shape) : outline(shape.e2), profile(shape.e1) {}
};

struct Gauge {
  float value;
  glm::vec3 gradient;  // with respect to the scaled point (x/a, y/b, z/c)
};

// N = ‖(‖(u, v)‖_p2, w)‖_p1 = F^(e1/2) at the scaled point (u, v, w), since F's first term is
// ‖(u, v)‖_p2 to the power 2/e1.
Gauge gauge(glm::vec3 p, const Exponents& e) {
  const PNorm in_plane = p_norm(p.x, p.y, e.outline);
  const PNorm across = p_norm(in_plane.value, p.z, e.profile);
  return {across.value, {across.d_dx * in_plane.d_dx, across.d_dx * in_plane.d_dy, across.d_dy}};
}

}  // namespace

float superellipsoid_gauge(const Superellipsoid& flake, glm::vec3 point) {
  return gauge(point / flake.half_axes, Exponents(flake.shape)).value;
}

bool intersect_superellipsoid(const Superellipsoid& flake, const Ray& ray, FlakeHit& hit) {
  // The bracket: the ray clipped to the bounding box, in coordinates scaled to the unit cube. In double, and
  // the iteration then starts from the bracket's start point rounded to float: in float, a ray from 1 m away
  // would carry 1e-3 of a flake's width (and 3% of its thickness) of rounding into every evaluation.
  const glm::dvec3 axes(flake.half_axes);
  const glm::dvec3 origin = glm::dvec3(ray.origin) / axes, direction = glm::dvec3(ray.direction) / axes;
  if (direction == glm::dvec3(0.0)) return false;
  double t0 = ray.t_min, t1 = ray.t_max;
  for (int i = 0; i < 3; ++i) {
    if (direction[i] == 0.0) {
      if (std::fabs(origin[i]) > 1.0) return false;
      continue;
    }
    const double inv = 1.0 / direction[i];
    double near = (-1.0 - origin[i]) * inv, far = (1.0 - origin[i]) * inv;
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
  }
  if (!(t0 <= t1)) return false;

  const glm::vec3 start(origin + t0 * direction), step_dir(direction);
  const float s_end = static_cast<float>(t1 - t0);
  const Exponents exponents(flake.shape);

  // Forward from the bracket's start to the first root; or, when the start is inside the flake (a ray from
  // inside, or cut by t_min), backward from the end to the exit. Either way g > 1 at the start point and
  // Newton moves monotonically towards the root nearest to it (convexity, see the header).
  float s = 0.0f;
  Gauge g = gauge(start, exponents);
  const bool forward = !(g.value < 1.0f - kGaugeTolerance);
  if (!forward) {
    s = s_end;
    g = gauge(start + s * step_dir, exponents);
    if (g.value < 1.0f - kGaugeTolerance) return false;  // both ends inside: by convexity, all of it
  }
  float slope = glm::dot(g.gradient, step_dir);
  int steps = 0;
  while (g.value - 1.0f > kGaugeTolerance) {
    if (++steps > kMaxNewtonSteps) return false;  // grazing within the tolerance: a tangent ray
    // The slope must point downhill towards the root; if it does not, g only grows from here on (convexity),
    // and if the tangent's root lies outside the bracket, g, above its tangent, stays above 1 up to the end.
    if (forward ? !(slope < 0.0f) : !(slope > 0.0f)) return false;
    s -= (g.value - 1.0f) / slope;
    if (!(s >= 0.0f && s <= s_end)) return false;
    g = gauge(start + s * step_dir, exponents);
    slope = glm::dot(g.gradient, step_dir);
  }
  // One more Newton step squares the remaining error of t; kept inside the bracket (a start exactly on the
  // surface may be a little inside in float). Only a ray nearly tangent to the surface moves far in it (the
  // tolerance over a small slope), and there the normal is taken again at the point it lands on.
  if (slope != 0.0f) {
    const float landed = std::clamp(s - (g.value - 1.0f) / slope, 0.0f, s_end);
    const glm::vec3 moved = (landed - s) * step_dir;
    s = landed;
    if (std::max({std::fabs(moved.x), std::fabs(moved.y), std::fabs(moved.z)}) > 1e-5f) {
      g = gauge(start + s * step_dir, exponents);
    }
  }

  hit.t = static_cast<float>(std::clamp(t0 + static_cast<double>(s), t0, t1));
  // ∇_x N = ∇_u N / a. The gradient of a norm at a point with N ≈ 1 is never 0 (its dual norm is 1).
  hit.normal = glm::normalize(g.gradient / flake.half_axes);
  return true;
}

bool intersect_platelet(const Superellipsoid& flake, const Ray& ray, FlakeHit& hit) {
  if (ray.direction.z == 0.0f) return false;
  const float t = -ray.origin.z / ray.direction.z;
  if (!(t >= ray.t_min && t <= ray.t_max)) return false;
  const float u = std::fabs((ray.origin.x + t * ray.direction.x) / flake.half_axes.x);
  const float v = std::fabs((ray.origin.y + t * ray.direction.y) / flake.half_axes.y);
  // For e2 ≤ 2 the superellipse lies between the diamond |u| + |v| ≤ 1 and the square max(|u|, |v|) ≤ 1, and
  // on the same side of the unit circle as e2 is of 1 (inside it for e2 ≥ 1): most rays are decided without
  // a power.
  if (std::max(u, v) > 1.0f) return false;
  if (u + v > 1.0f) {
    const float e2 = flake.shape.e2, r2 = u * u + v * v;
    const auto inside_outline = [&] { return std::pow(u, 2.0f / e2) + std::pow(v, 2.0f / e2) <= 1.0f; };
    const bool inside = e2 < 1.0f ? r2 <= 1.0f || inside_outline() : r2 <= 1.0f && (e2 == 1.0f || inside_outline());
    if (!inside) return false;
  }
  hit.t = t;
  hit.normal = glm::vec3(0.0f, 0.0f, ray.direction.z > 0.0f ? -1.0f : 1.0f);
  return true;
}

}  // namespace urushi
