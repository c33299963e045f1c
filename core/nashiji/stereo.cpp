#include "core/nashiji/stereo.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "core/image/colour.h"

namespace urushi {

std::pair<EyeView, EyeView> stereo_views(const glm::mat4& view, float fov_y_deg, float aspect, float near, float far,
                                         const StereoRig& rig) {
  const float top = near * std::tan(glm::radians(fov_y_deg) / 2.0f), half_width = top * aspect;
  const float s = rig.interocular_m / 2.0f, shift = s * near / rig.convergence_m;
  EyeView left, right;
  left.view = glm::translate(glm::mat4(1.0f), glm::vec3(s, 0.0f, 0.0f)) * view;
  left.projection = glm::frustum(-half_width + shift, half_width + shift, -top, top, near, far);
  right.view = glm::translate(glm::mat4(1.0f), glm::vec3(-s, 0.0f, 0.0f)) * view;
  right.projection = glm::frustum(-half_width - shift, half_width - shift, -top, top, near, far);
  return {left, right};
}

ImageRgba8 side_by_side(const ImageRgba8& left, const ImageRgba8& right, bool cross_eyed) {
  const ImageRgba8& a = cross_eyed ? right : left;
  const ImageRgba8& b = cross_eyed ? left : right;
  ImageRgba8 out(a.width() + b.width(), std::max(a.height(), b.height()));
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) out.at(x, y) = a.at(x, y);
  for (int y = 0; y < b.height(); ++y)
    for (int x = 0; x < b.width(); ++x) out.at(a.width() + x, y) = b.at(x, y);
  return out;
}

ImageRgba8 anaglyph(const ImageRgba8& left, const ImageRgba8& right) {
  // Dubois (2001), red–cyan: the least-squares projection of the two eyes' colours onto what the glasses pass.
  static const glm::mat3 kLeft =
      glm::transpose(glm::mat3(0.456f, 0.500f, 0.176f, -0.040f, -0.038f, -0.016f, -0.015f, -0.021f, -0.005f));
  static const glm::mat3 kRight =
      glm::transpose(glm::mat3(-0.043f, -0.088f, -0.002f, 0.378f, 0.734f, -0.018f, -0.072f, -0.113f, 1.226f));
  ImageRgba8 out(std::min(left.width(), right.width()), std::min(left.height(), right.height()));
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      const Rgba8 a = left.at(x, y), b = right.at(x, y);
      const glm::vec3 la(srgb8_to_linear(a.r), srgb8_to_linear(a.g), srgb8_to_linear(a.b));
      const glm::vec3 lb(srgb8_to_linear(b.r), srgb8_to_linear(b.g), srgb8_to_linear(b.b));
      const glm::vec3 c = glm::clamp(kLeft * la + kRight * lb, 0.0f, 1.0f);
      out.at(x, y) = {linear_to_srgb8(c.r), linear_to_srgb8(c.g), linear_to_srgb8(c.b), 255};
    }
  return out;
}

}  // namespace urushi
