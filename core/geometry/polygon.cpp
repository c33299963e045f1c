#include "core/geometry/polygon.h"

#include <cmath>
#include <cstddef>

namespace urushi {
namespace {

// Ear clipping costs O(n^2) per polygon; past this size an outline is a stress test, not a model.
constexpr std::size_t kMaxEarClippingCorners = 256;

void fan(std::span<const unsigned> ring, std::vector<glm::uvec3>& triangles) {
  for (std::size_t i = 1; i + 1 < ring.size(); ++i) triangles.emplace_back(ring[0], ring[i], ring[i + 1]);
}

double cross2(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x * b.y - a.y * b.x;
}

// Inclusive of the edges: a point on an ear's edge would make that ear cut the polygon.
bool inside_triangle(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return cross2(b - a, p - a) >= 0.0 && cross2(c - b, p - b) >= 0.0 && cross2(a - c, p - c) >= 0.0;
}

glm::dvec3 newell_normal(std::span<const glm::vec3> corners) {
  glm::dvec3 n(0.0);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    glm::dvec3 a(corners[i]);
    glm::dvec3 b(corners[(i + 1) % corners.size()]);
    n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  return n;
}

}  // namespace

void triangulate_polygon(std::span<const glm::vec3> corners, std::vector<glm::uvec3>& triangles) {
  const std::size_t n = corners.size();
  if (n < 3) return;
  if (n == 3) {
    triangles.emplace_back(0u, 1u, 2u);
    return;
  }
  std::vector<unsigned> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = static_cast<unsigned>(i);

  const glm::dvec3 normal = newell_normal(corners);
  const double normal_length = glm::length(normal);
  if (!(normal_length > 0.0) || !std::isfinite(normal_length) || n > kMaxEarClippingCorners) {
    fan(ring, triangles);
    return;
  }
  // A basis (u, w) of the plane with u x w along the normal, so the polygon winds counter-clockwise in it.
  const glm::dvec3 axis = normal / normal_length;
  const glm::dvec3 helper = std::abs(axis.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(axis, helper));
  const glm::dvec3 w = glm::cross(axis, u);
  std::vector<glm::dvec2> flat(n);
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 p(corners[i]);
    flat[i] = glm::dvec2(glm::dot(p, u), glm::dot(p, w));
  }

  // Collinear corners count as convex, so a fan stays the answer for quads with a straight angle.
  bool convex = true;
  for (std::size_t i = 0; i < n && convex; ++i) {
    const glm::dvec2& prev = flat[(i + n - 1) % n];
    const glm::dvec2& next = flat[(i + 1) % n];
    convex = cross2(flat[i] - prev, next - flat[i]) >= 0.0;
  }
  if (convex) {
    fan(ring, triangles);
    return;
  }

  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    bool clipped = false;
    for (std::size_t i = 0; i < m && !clipped; ++i) {
      const unsigned ia = ring[(i + m - 1) % m];
      const unsigned ib = ring[i];
      const unsigned ic = ring[(i + 1) % m];
      const glm::dvec2 &a = flat[ia], &b = flat[ib], &c = flat[ic];
      if (cross2(b - a, c - b) <= 0.0) continue;  // reflex or flat: not an ear
      bool blocked = false;
      for (std::size_t j = 0; j < m && !blocked; ++j) {
        const unsigned ip = ring[j];
        if (ip == ia || ip == ib || ip == ic) continue;
        const glm::dvec2& p = flat[ip];
        if (p == a || p == b || p == c) continue;  // a repeated corner touches, it does not block
        blocked = inside_triangle(p, a, b, c);
      }
      if (blocked) continue;
      triangles.emplace_back(ia, ib, ic);
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) break;  // no ear left: the outline is not simple
  }
  fan(ring, triangles);
}

}  // namespace urushi
