// The coat slab's shading formulas four rays at a time, one ray per lane (CoatSlab::shade_lanes, coat_slab.h:
// the flat panel's packets). Each function does, lane for lane, the operations of its scalar twin — glm's dot,
// normalize and refract, and core/brdf's exact Fresnel, GGX, Beckmann and Schlick (models.h) that the varnish
// and the flakes use (optics.h) — in the same order, with nothing contracted on the baseline targets: the same
// bits as the scalar path, at a fraction of the instructions, and no branches on what each ray met.
#pragma once

#include <cmath>
#include <glm/glm.hpp>
#include <numbers>

#include "core/base/simd.h"

namespace urushi::coat_lanes {

using simd::f32x4;
using simd::i32x4;

inline f32x4 splat(float v) {
  return f32x4{v, v, v, v};
}  // not {} + v, which turns −0 into +0

// Lane k of each member is ray k's.
struct Vec3 {
  f32x4 x, y, z;
  static Vec3 splat(const glm::vec3& v) {
    return {coat_lanes::splat(v.x), coat_lanes::splat(v.y), coat_lanes::splat(v.z)};
  }
  glm::vec3 lane(int k) const { return {x[k], y[k], z[k]}; }
  void set_lane(int k, const glm::vec3& v) {
    x[k] = v.x;
    y[k] = v.y;
    z[k] = v.z;
  }
};

inline Vec3 operator-(const Vec3& a) {
  return {-a.x, -a.y, -a.z};
}
inline Vec3 operator+(const Vec3& a, const Vec3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(const Vec3& a, const Vec3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator*(const Vec3& a, const Vec3& b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
inline Vec3 operator*(f32x4 s, const Vec3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline Vec3 operator/(const Vec3& a, f32x4 s) {
  return {a.x / s, a.y / s, a.z / s};
}
inline Vec3 select(i32x4 mask, const Vec3& a, const Vec3& b) {
  return {mask ? a.x : b.x, mask ? a.y : b.y, mask ? a.z : b.z};
}

// std::max, std::min and std::clamp lane for lane (their comparisons, so their answers for ties and signed zeros).
inline f32x4 max(f32x4 a, f32x4 b) {
  return a < b ? b : a;
}
inline f32x4 min(f32x4 a, f32x4 b) {
  return b < a ? b : a;
}
inline f32x4 clamp(f32x4 v, float lo, float hi) {
  const f32x4 l = splat(lo), h = splat(hi);
  return v < l ? l : (h < v ? h : v);
}

// glm::dot: (x·x' + y·y') + z·z'.
inline f32x4 dot(const Vec3& a, const Vec3& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
// glm::length and glm::normalize (v times 1/√(v·v)).
inline f32x4 length(const Vec3& v) {
  return simd::sqrt(dot(v, v));
}
inline Vec3 normalize(const Vec3& v) {
  return (1.0f / simd::sqrt(dot(v, v))) * v;
}

// glm::refract(i, (0, 0, 1), eta), the normal's zeros multiplied as glm multiplies them.
inline Vec3 refract_up(const Vec3& i, float eta) {
  const f32x4 zero{}, d = (zero * i.x + zero * i.y) + i.z;
  const f32x4 k = 1.0f - eta * eta * (1.0f - d * d);
  const f32x4 s = eta * d + simd::sqrt(k);
  const Vec3 r{eta * i.x - s * zero, eta * i.y - s * zero, eta * i.z - s};
  return select(k >= 0.0f, r, Vec3{zero, zero, zero});
}

// models.h's fresnel_dielectric: exact, unpolarised, seen from outside at cos θ.
inline f32x4 fresnel_dielectric(f32x4 cos_theta, float eta) {
  const f32x4 c = clamp(cos_theta, 0.0f, 1.0f);
  const f32x4 sin2_t = (1.0f - c * c) / (eta * eta);
  const f32x4 ct = simd::sqrt(max(splat(0.0f), 1.0f - sin2_t));  // the max only keeps lanes past TIR finite
  const f32x4 rs = (c - eta * ct) / (c + eta * ct);
  const f32x4 rp = (eta * c - ct) / (eta * c + ct);
  return sin2_t >= 1.0f ? splat(1.0f) : 0.5f * (rs * rs + rp * rp);
}

// models.h's schlick_weight, ggx_distribution and ggx_smith_g1.
inline f32x4 schlick_weight(f32x4 cos_theta) {
  const f32x4 m = 1.0f - clamp(cos_theta, 0.0f, 1.0f);
  const f32x4 m2 = m * m;
  return m2 * m2 * m;
}
inline f32x4 ggx_distribution(float alpha, f32x4 cos_h) {
  const f32x4 c2 = cos_h * cos_h;
  const float r2 = alpha * alpha;
  const f32x4 d = c2 * (r2 - 1.0f) + 1.0f;
  const f32x4 value = r2 * std::numbers::inv_pi_v<float> / (d * d);
  return cos_h <= 0.0f ? splat(0.0f) : value;
}
inline f32x4 ggx_smith_g1(float alpha, f32x4 cos_theta) {
  const f32x4 tan_theta = simd::sqrt(max(splat(0.0f), 1.0f - cos_theta * cos_theta)) / cos_theta;
  const f32x4 a2t2 = alpha * alpha * tan_theta * tan_theta;
  const f32x4 value = 2.0f / (1.0f + simd::sqrt(1.0f + a2t2));
  return cos_theta <= 0.0f ? splat(0.0f) : tan_theta == 0.0f ? splat(1.0f) : value;
}

// models.h's beckmann_distribution (its exponential by std::exp, lane by lane: exp_lanes differs by an ulp)
// and beckmann_smith_g1.
inline f32x4 beckmann_distribution(float m, f32x4 cos_h) {
  const f32x4 c2 = cos_h * cos_h;
  const float r2 = m * m;
  const f32x4 tan2 = (1.0f - c2) / c2;
  const f32x4 arg = -tan2 / r2;
  const f32x4 e{std::exp(arg[0]), std::exp(arg[1]), std::exp(arg[2]), std::exp(arg[3])};
  const f32x4 value = e * std::numbers::inv_pi_v<float> / (r2 * c2 * c2);
  return cos_h <= 0.0f ? splat(0.0f) : value;
}
inline f32x4 beckmann_smith_g1(float m, f32x4 cos_theta) {
  const f32x4 tan_theta = simd::sqrt(max(splat(0.0f), 1.0f - cos_theta * cos_theta)) / cos_theta;
  const f32x4 a = 1.0f / (m * tan_theta);
  const f32x4 value = (3.535f * a + 2.181f * a * a) / (1.0f + 2.276f * a + 2.577f * a * a);
  return cos_theta <= 0.0f ? splat(0.0f) : ((tan_theta == 0.0f) | (a >= 1.6f)) ? splat(1.0f) : value;
}

// max(r, g, b) ≥ threshold, as CoatSlab::shade's visible() asks it of a colour.
inline i32x4 at_least(const Vec3& c, float threshold) {
  const f32x4 t = splat(threshold);
  return (c.x >= t) | (c.y >= t) | (c.z >= t);
}

}  // namespace urushi::coat_lanes
