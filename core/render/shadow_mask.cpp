#include "core/render/shadow_mask.h"

#include <algorithm>
#include <cmath>

namespace urushi {
namespace {

// ARB_shadow's LINEAR comparison with CLAMP_TO_EDGE, as shadow_sampler.cpp computes it for one fragment.
float lit(const Texture& map, float s, float t, float r) {
  const Texture::Level& level = map.level(0);
  const float w = static_cast<float>(level.width), h = static_cast<float>(level.height);
  const auto coordinate = [](float x, float size) {
    float u = x * size;
    u = u == u ? std::clamp(u, -1073741824.0f, 1073741824.0f) : 0.0f;
    u = std::min(u, size) - 0.5f;
    return std::max(u, 0.0f);
  };
  const float u = coordinate(s, w), v = coordinate(t, h);
  const int i0 = static_cast<int>(std::floor(u)), j0 = static_cast<int>(std::floor(v));
  const float a = u - static_cast<float>(i0), b = v - static_cast<float>(j0);
  const int x0 = std::clamp(i0, 0, level.width - 1), x1 = std::clamp(i0 + 1, 0, level.width - 1);
  const int y0 = std::clamp(j0, 0, level.height - 1), y1 = std::clamp(j0 + 1, 0, level.height - 1);
  const float* d = level.depth.data();
  const auto pass = [&](int x, int y) { return r <= d[static_cast<std::size_t>(y) * level.width + x]; };
  const float row0 = (pass(x0, y0) ? 1.0f - a : 0.0f) + (pass(x1, y0) ? a : 0.0f);
  const float row1 = (pass(x0, y1) ? 1.0f - a : 0.0f) + (pass(x1, y1) ? a : 0.0f);
  return row0 + (row1 - row0) * b;
}

}  // namespace

void set_light(const SphereLight& light, glm::vec3 towards, LightShadow& shadow) {
  const Rgb& c = light.colour;
  shadow.towards = glm::normalize(towards);
  shadow.radiance = std::max(light.intensity * (0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b), 0.0f);
}

void apply_shadow_masks(Framebuffer& picture, const glm::mat4& projection, std::span<const LightShadow> shadows,
                        ThreadPool& pool) {
  if (shadows.empty()) return;
  const glm::mat4 unproject = glm::inverse(projection);
  const int width = picture.width(), height = picture.height();
  const float sx = 2.0f / static_cast<float>(width), sy = 2.0f / static_cast<float>(height);
  const auto eye_at = [&](int x, int y) {
    const float z = picture.depth_row(y)[x];
    const glm::vec4 clip((static_cast<float>(x) + 0.5f) * sx - 1.0f, (static_cast<float>(y) + 0.5f) * sy - 1.0f,
                         z * 2.0f - 1.0f, 1.0f);
    return unproject * clip;  // homogeneous: the eye planes are linear in it
  };
  const auto point = [](const glm::vec4& e) { return glm::vec3(e) / e.w; };
  constexpr int kBand = 16;
  pool.parallel_for(static_cast<std::size_t>((height + kBand - 1) / kBand), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand, y1 = std::min(height, y0 + kBand);
    // The band's eye-space points and the rows either side, each unprojected once.
    const int first = std::max(y0 - 1, 0), last = std::min(y1, height - 1);
    std::vector<glm::vec4> eyes(static_cast<std::size_t>(last - first + 1) * static_cast<std::size_t>(width));
    std::vector<glm::vec3> points(eyes.size());
    for (int y = first; y <= last; ++y)
      for (int x = 0; x < width; ++x) {
        const std::size_t i =
            static_cast<std::size_t>(y - first) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
        eyes[i] = eye_at(x, y);
        points[i] = point(eyes[i]);
      }
    const auto point_at = [&](int x, int y) {
      return points[static_cast<std::size_t>(y - first) * static_cast<std::size_t>(width) +
                    static_cast<std::size_t>(x)];
    };
    // The difference to the neighbour on one axis that is nearer in depth (a silhouette's far side is another
    // surface), from the pixel outwards.
    const auto tangent = [&](int x, int y, int dx, int dy, const glm::vec3& p) {
      const int xa = std::max(x - dx, 0), ya = std::max(y - dy, 0);
      const int xb = std::min(x + dx, width - 1), yb = std::min(y + dy, height - 1);
      const glm::vec3 a = point_at(xa, ya), b = point_at(xb, yb);
      return std::abs(b.z - p.z) <= std::abs(a.z - p.z) ? b - p : p - a;
    };
    for (int y = y0; y < y1; ++y) {
      const float* depth = picture.depth_row(y);
      RgbaF* colour = picture.colourf_row(y);
      for (int x = 0; x < width; ++x) {
        if (!(depth[x] < 1.0f)) continue;
        const std::size_t i =
            static_cast<std::size_t>(y - first) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
        const glm::vec4 eye = eyes[i];
        const glm::vec3 p = points[i];
        glm::vec3 n = glm::cross(tangent(x, y, 1, 0, p), tangent(x, y, 0, 1, p));
        if (glm::dot(n, p) > 0.0f) n = -n;  // towards the camera, at the eye's origin
        const float length = glm::length(n);
        if (!(length > 0.0f)) continue;
        n /= length;
        float total = 0.0f, hidden = 0.0f;
        for (const LightShadow& shadow : shadows) {
          const float part = shadow.radiance * std::max(glm::dot(n, shadow.towards), 0.0f);
          total += part;
          if (part <= 0.0f || !shadow.casts) continue;
          const auto& planes = shadow.map.eye_planes;
          const float q = glm::dot(planes[3], eye);
          if (!(q != 0.0f)) continue;
          const float l = lit(shadow.map.texture, glm::dot(planes[0], eye) / q, glm::dot(planes[1], eye) / q,
                              glm::dot(planes[2], eye) / q);
          hidden += part * (1.0f - l);
        }
        if (!(total > 0.0f) || hidden <= 0.0f) continue;
        const float mask = std::clamp(1.0f - hidden / total, 0.0f, 1.0f);
        colour[x].r *= mask;
        colour[x].g *= mask;
        colour[x].b *= mask;
      }
    }
  });
}

}  // namespace urushi
