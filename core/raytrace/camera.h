// The pinhole camera of the ray tracer, registered pixel for pixel with the rasterizer's: it is made from the
// same view and projection matrices (OpenGL conventions, core/raster/camera.h) and image size, and a ray
// through a position in window coordinates — x right, y UP, pixel (i, j)'s centre at (i + ½, j + ½), row 0 at
// the bottom, as in docs/fixed_function.md §1 — passes through every point the rasterizer projects to
// that position. Rays start at the eye (not on the near plane the rasterizer clips at) with unit direction,
// so t is a distance. The unprojection is done in double, so registration is limited by the float of the
// result only.
#pragma once

#include <glm/glm.hpp>

#include "core/raytrace/ray.h"

namespace urushi {

class RayCamera {
 public:
  // `projection` must be a perspective projection (glm::perspective, glFrustum): the eye is where its rays
  // meet.
  RayCamera(const glm::mat4& view, const glm::mat4& projection, int width, int height);

  Ray primary(float px, float py) const;
  // primary()'s directions of `count` window positions, in a loop the compiler can vectorise: the same bits.
  void directions(const glm::vec2* positions, int count, glm::vec3* out) const;

  glm::vec3 eye() const { return glm::vec3(eye_); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  // The unnormalised world direction through (px, py) is affine in them: per_x·px + per_y·py + at_origin.
  glm::dvec3 per_x_, per_y_, at_origin_;
  glm::dvec3 eye_;
  int width_, height_;
};

}  // namespace urushi
