#include "core/render/shadow_maps.h"

#include <algorithm>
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

ShadowProjection fit_directional_shadow(glm::vec3 towards_light, std::span<const glm::vec3> points, int size,
                                        float& texel_depth) {
  glm::vec3 lo(0.0f), hi(0.0f);
  for (std::size_t i = 0; i < points.size(); ++i) {
    lo = i == 0 ? points[i] : glm::min(lo, points[i]);
    hi = i == 0 ? points[i] : glm::max(hi, points[i]);
  }
  ShadowProjection p = fit_directional_shadow(towards_light, Bounds{lo, hi});
  glm::vec3 llo(0.0f), lhi(0.0f);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::vec3 q(p.view * glm::vec4(points[i], 1.0f));
    llo = i == 0 ? q : glm::min(llo, q);
    lhi = i == 0 ? q : glm::max(lhi, q);
  }
  // A margin of a texel or so keeps the outermost silhouettes off the map's clamped edge.
  const glm::vec3 margin = 0.01f * (lhi - llo) + glm::vec3(1e-6f);
  llo -= margin;
  lhi += margin;
  p.projection = glm::ortho(llo.x, lhi.x, llo.y, lhi.y, -lhi.z, -llo.z);  // the light looks down −z
  const float texel = std::max(lhi.x - llo.x, lhi.y - llo.y) / static_cast<float>(size);
  texel_depth = texel / (lhi.z - llo.z);
  return p;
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
