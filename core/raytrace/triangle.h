// The watertight ray–triangle test of Woop, Benthin & Wald, "Watertight Ray/Triangle Intersection" (JCGT
// 2013). The ray is turned once into a shear that maps it onto the +z axis of a permuted frame; every vertex
// is then moved into that frame by the same arithmetic whichever triangle it belongs to, and the 2-D edge
// functions U, V, W of a shared edge are computed from the same two sheared vertices, one triangle's as the
// exact negation of its neighbour's (a·b − c·d and c·d − a·b round to opposite values). So a ray through a
// shared edge or vertex of a closed mesh hits at least one of the triangles there: nothing leaks between
// them. Edge functions that come out exactly 0 in float are recomputed in double, which settles the ties
// float cannot.
//
// The antisymmetry needs the products rounded separately: urushi is compiled with -ffp-contract=off
// (cmake/UrushiWarnings.cmake), or an FMA would round a·b − c·d differently from its negation.
//
// Both faces are hit (no culling): the exhibit's pieces include single-sided shells seen from both sides.
#pragma once

#include <cmath>
#include <glm/glm.hpp>
#include <utility>

#include "core/raytrace/ray.h"

namespace urushi {

// The per-ray part of the test, computed once per ray.
struct ShearedRay {
  glm::vec3 origin;
  int kx, ky, kz;  // the permutation: kz the largest |direction| component
  float sx, sy, sz;
  float t_min, t_max;

  explicit ShearedRay(const Ray& ray) : origin(ray.origin), t_min(ray.t_min), t_max(ray.t_max) {
    const glm::vec3 a = glm::abs(ray.direction);
    kz = a.x >= a.y ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
    kx = kz == 2 ? 0 : kz + 1;
    ky = kx == 2 ? 0 : kx + 1;
    // Keep the winding of the permuted frame: a negative z would mirror it and flip the edge functions'
    // signs.
    if (ray.direction[kz] < 0.0f) std::swap(kx, ky);
    sx = ray.direction[kx] / ray.direction[kz];
    sy = ray.direction[ky] / ray.direction[kz];
    sz = 1.0f / ray.direction[kz];
  }
};

struct TriangleHit {
  float t, b1, b2;
};

// Whether the ray hits the triangle (p0, p1, p2) at some t in [ray.t_min, t_max]; t_max is passed apart so
// that a traversal can shrink it to the closest hit so far.
inline bool intersect_triangle(const ShearedRay& ray, const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2,
                               float t_max, TriangleHit& hit) {
  const glm::vec3 a = p0 - ray.origin, b = p1 - ray.origin, c = p2 - ray.origin;
  const float ax = a[ray.kx] - ray.sx * a[ray.kz], ay = a[ray.ky] - ray.sy * a[ray.kz];
  const float bx = b[ray.kx] - ray.sx * b[ray.kz], by = b[ray.ky] - ray.sy * b[ray.kz];
  const float cx = c[ray.kx] - ray.sx * c[ray.kz], cy = c[ray.ky] - ray.sy * c[ray.kz];
  float u = cx * by - cy * bx;
  float v = ax * cy - ay * cx;
  float w = bx * ay - by * ax;
  if (u == 0.0f || v == 0.0f || w == 0.0f) {
    // Products of two floats are exact in double, so these differences are rounded only once.
    u = static_cast<float>(double(cx) * double(by) - double(cy) * double(bx));
    v = static_cast<float>(double(ax) * double(cy) - double(ay) * double(cx));
    w = static_cast<float>(double(bx) * double(ay) - double(by) * double(ax));
  }
  if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return false;
  const float det = u + v + w;
  if (det == 0.0f) return false;  // seen edge-on, or degenerate
  const float t_scaled = u * (ray.sz * a[ray.kz]) + v * (ray.sz * b[ray.kz]) + w * (ray.sz * c[ray.kz]);
  const float inv_det = 1.0f / det;
  const float t = t_scaled * inv_det;
  if (!(t >= ray.t_min && t <= t_max)) return false;
  hit = {t, v * inv_det, w * inv_det};
  return true;
}

}  // namespace urushi
