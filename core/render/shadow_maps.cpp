#include "core/render/shadow_maps.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace urushi {

ShadowProjection fit_directional_shadow(glm::vec3 towards_light, glm::vec3 centre, float radius) {
  const float length = glm::length(towards_light);
  const glm::vec3 d = length > 0.0f ? towards_light / length : glm::vec3(0, 1, 0);
  const float r = radius > 0.0f ? radius : 1.0f;
  // Any up vector not along the light: the map's rotation about its axis changes nothing but texel layout.
  const glm::vec3 up = std::abs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
  ShadowProjection p;
  p.view = glm::lookAt(centre + 2.0f * r * d, centre, up);
  p.projection = glm::ortho(-r, r, -r, r, r, 3.0f * r);
  return p;
}

ShadowProjection fit_directional_shadow(glm::vec3 towards_light, const Bounds& bounds) {
  const glm::vec3 centre = 0.5f * (bounds.min + bounds.max);
  return fit_directional_shadow(towards_light, centre, 0.5f * glm::length(bounds.max - bounds.min));
}

std::array<glm::vec4, 4> shadow_eye_planes(const ShadowProjection& light, const glm::mat4& camera_view, float bias) {
  // Clip space [−1, 1] → texture and window depth [0, 1] (glDepthRange(0, 1)).
  const glm::mat4 to_unit =
      glm::translate(glm::mat4(1.0f), glm::vec3(0.5f)) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
  const glm::mat4 m = to_unit * light.view_projection() * glm::inverse(camera_view);
  std::array<glm::vec4, 4> planes;
  for (int row = 0; row < 4; ++row)
    planes[static_cast<std::size_t>(row)] = glm::vec4(m[0][row], m[1][row], m[2][row], m[3][row]);
  planes[2].w -= bias;  // orthographic: q = 1, so this is r − bias everywhere
  return planes;
}

}  // namespace urushi
