#include "core/raytrace/camera.h"

#include <cmath>

namespace urushi {

RayCamera::RayCamera(const glm::mat4& view, const glm::mat4& projection, int width, int height)
    : width_(width), height_(height) {
  const glm::dmat4 inverse_projection = glm::inverse(glm::dmat4(projection));
  const glm::dmat4 inverse_view = glm::inverse(glm::dmat4(view));
  eye_ = glm::dvec3(inverse_view[3]);
  // Window → NDC on the near plane → eye space, where the eye is the origin, so the point is the direction. A
  // perspective projection's last row is (0, 0, −1, 0), so its inverse's w does not depend on x and y, and
  // the whole map is affine in (px, py): three vectors, worked out once.
  const glm::dmat3 eye_to_world(inverse_view);
  auto direction = [&](double px, double py) {
    const glm::dvec4 h = inverse_projection * glm::dvec4(2.0 * px / width - 1.0, 2.0 * py / height - 1.0, -1.0, 1.0);
    return eye_to_world * (glm::dvec3(h) / h.w);
  };
  at_origin_ = direction(0.0, 0.0);
  per_x_ = direction(1.0, 0.0) - at_origin_;
  per_y_ = direction(0.0, 1.0) - at_origin_;
}

Ray RayCamera::primary(float px, float py) const {
  const glm::dvec3 d = per_x_ * static_cast<double>(px) + per_y_ * static_cast<double>(py) + at_origin_;
  Ray ray;
  ray.origin = glm::vec3(eye_);
  ray.direction = glm::vec3(d * (1.0 / std::sqrt(glm::dot(d, d))));
  return ray;
}

void RayCamera::directions(const glm::vec2* positions, int count, glm::vec3* out) const {
  for (int i = 0; i < count; ++i) {
    const double px = positions[i].x, py = positions[i].y;
    const double x = per_x_.x * px + per_y_.x * py + at_origin_.x, y = per_x_.y * px + per_y_.y * py + at_origin_.y,
                 z = per_x_.z * px + per_y_.z * py + at_origin_.z;
    const double scale = 1.0 / std::sqrt(x * x + y * y + z * z);
    out[i] = glm::vec3(static_cast<float>(x * scale), static_cast<float>(y * scale), static_cast<float>(z * scale));
  }
}

}  // namespace urushi
