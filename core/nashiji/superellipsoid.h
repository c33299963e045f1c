// Ray tests against one nashiji flake (paper §5: the sparkles are "implicit superquadric functions"), in the
// flake's own frame (core/nashiji/flake.h): the superellipsoid
//   F(x, y, z) = (|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) = 1
// with c ≪ a (a platelet, c/a ~ 0.01–0.1) and exponents as small as ~0.05 (sharp rims and corners).
//
// The exact test does not solve F = 1. It works on the gauge N = F^(e1/2) (the superellipsoid's Minkowski
// functional) of the scaled point (x/a, y/b, z/c), written as two nested p-norms,
//   N = ‖(‖(x/a, y/b)‖_p2, z/c)‖_p1,   p2 = 2/e2, p1 = 2/e1,
// each evaluated as max·(1 + (min/max)^p)^(1/p), so that no power of a coordinate under- or overflows (F
// itself spans 1e-40 … 1e6 across one flake for e1 = 0.05, and near the surface F − 1 ≈ (2/e1)·(N − 1), so
// F's float rounding is 2/e1 times N's: Newton on F in float misses 40% of the hits of the test's rays).
// For e1, e2 ≤ 2 both p ≥ 1, so N is a norm and g(t) = N(ray(t)) is convex along the whole ray. A convex g
// meets the level 1 in at most two points, and Newton's method started where g > 1 and g' < 0 — the entry
// into the bounding box, where N ≥ 1 — moves monotonically towards the first root and never past it: its
// tangent lies below g. So the iteration cannot step over a thin part of the platelet, whatever its
// thickness, and it knows a miss for sure when the slope turns non-negative while g > 1 (the minimum is above
// 1) or when the tangent's root lies beyond the bracket (g stays above its tangent). A ray starting inside
// the flake is handled the same way from the far end of the bracket, towards its exit.
//
// Cost (bench/bench_nashiji.cpp measures it; docs/nashiji.md has the figures): the exact test takes 2–4
// evaluations of N with its gradient, plus the double-precision bracket and the normal. An evaluation is two
// p-norms, each a root (1 + ratio^p)^(1/p) by powf (a square root for
// e = 1) and ratio^(p−1), by products where p − 1 is whole (e = 1, 0.5, 0.2, 0.1, 0.05…), else by powf;
// both are skipped where ratio^(p−1) is below float rounding — for small exponents, most of the flake away
// from its rims. The platelet test is one plane intersection, dozens of times cheaper.
//
// The platelet test is the fast approximation: the superellipse |x/a|^(2/e2) + |y/b|^(2/e2) ≤ 1 of zero
// thickness in the plane z = 0, one plane intersection and one inside test. It differs from the exact flake
// by at most c/|cos θ| along a unit ray at angle θ to the flake normal, and on hit or miss only near the rim.
//
// Both tests are pure functions of their float inputs (bit-identical results for identical inputs). Rays
// follow core/raytrace/ray.h: the segment origin + t·direction, t in [t_min, t_max] both ends included, the
// direction not necessarily unit length; t_min is no self-intersection epsilon.
#pragma once

#include <glm/glm.hpp>

#include "core/nashiji/flake.h"
#include "core/raytrace/ray.h"

namespace urushi {

struct Superellipsoid {
  glm::vec3 half_axes{1e-4f, 1e-4f, 2e-6f};  // a, b, c, as Flake::half_axes
  FlakeShape shape;                          // e1, e2 in (0, 2]: convex (the exact test relies on it)
};

struct FlakeHit {
  float t = 0.0f;
  // Flake frame, unit; the exact test's is outward, the platelet's faces the ray.
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
};

// The nearest t in [ray.t_min, ray.t_max] where the ray crosses the flake's surface (for a ray starting
// inside the flake, its exit), to ~1e-6 of the flake's size, and the outward normal from the analytic
// gradient.
bool intersect_superellipsoid(const Superellipsoid& flake, const Ray& ray, FlakeHit& hit);

// The fast path: the zero-thickness superellipse in z = 0; a ray in the plane (direction.z = 0) misses.
bool intersect_platelet(const Superellipsoid& flake, const Ray& ray, FlakeHit& hit);

// N = F^(e1/2) at a point of the flake frame: < 1 inside, 1 on the surface, homogeneous of degree 1.
float superellipsoid_gauge(const Superellipsoid& flake, glm::vec3 point);

}  // namespace urushi
