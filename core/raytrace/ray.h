// Rays and hits of core/raytrace. A ray is the segment origin + t·direction for t in [t_min, t_max], both
// ends included (Embree's convention, so the two can be compared ray for ray). The direction need not be unit
// length; t is in units of it (primary rays from RayCamera are unit length, so there t is a distance in
// metres).
//
// t_min is NOT a self-intersection epsilon the tracer adds: a ray leaving a surface with t_min = 0 may hit
// that surface again. Callers offset secondary rays themselves — move the origin off the surface along the
// geometric normal by an amount scaled to the coordinates' magnitude (Wächter & Binder, "A fast and robust
// method for avoiding self-intersection", Ray Tracing Gems ch. 6), or give t_min a few ulps of the scene's
// size.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <limits>

namespace urushi {

struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};
  float t_min = 0.0f;
  float t_max = std::numeric_limits<float>::infinity();
};

// The closest hit: the `triangle`-th triangle of the mesh added as `instance`, at origin + t·direction, with
// the barycentrics of its vertices 1 and 2 (vertex 0 has 1 − b1 − b2), for interpolating normals and uvs.
struct Hit {
  float t = std::numeric_limits<float>::infinity();
  std::uint32_t instance = 0;
  std::uint32_t triangle = 0;
  float b1 = 0.0f, b2 = 0.0f;
};

}  // namespace urushi
