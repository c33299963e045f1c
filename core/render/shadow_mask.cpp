#include "core/render/shadow_mask.h"

#include <algorithm>
#include <vector>

#include "core/render/shadow_mask_kernel.h"

namespace urushi {
void set_light(const SphereLight& light, glm::vec3 towards, LightShadow& shadow) {
  const Rgb& c = light.colour;
  shadow.towards = glm::normalize(towards);
  shadow.radiance = std::max(light.intensity * (0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b), 0.0f);
}

void choose_casting_lamps(std::span<LightShadow> lamps, float min_share) {
  float total = 0.0f;
  for (const LightShadow& lamp : lamps) total += lamp.radiance;
  for (LightShadow& lamp : lamps) lamp.casts = !(min_share > 0.0f) || lamp.radiance >= min_share * total;
}

void apply_shadow_masks(Framebuffer& picture, const glm::mat4& projection, std::span<const LightShadow> shadows,
                        ThreadPool& pool) {
  if (shadows.empty()) return;
  std::vector<shadow_kernel::Light> lights;
  for (const LightShadow& shadow : shadows) {
    shadow_kernel::Light light;
    light.radiance = shadow.radiance;
    light.towards = shadow.towards;
    light.casts = shadow.casts && !shadow.map.texture.empty() && !shadow.map.texture.level(0).depth.empty();
    if (light.casts) {
      const Texture::Level& level = shadow.map.texture.level(0);
      light.planes = shadow.map.eye_planes;
      light.depth = level.depth.data();
      light.width = level.width;
      light.height = level.height;
    }
    lights.push_back(light);
  }
  const glm::mat4 unproject = glm::inverse(projection);
  const int height = picture.height();
  constexpr int kBand = 16;
  pool.parallel_for(static_cast<std::size_t>((height + kBand - 1) / kBand), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand;
    shadow_kernel::mask_band(picture, unproject, y0, std::min(height, y0 + kBand), lights);
  });
}

}  // namespace urushi
