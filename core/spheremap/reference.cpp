#include "core/spheremap/reference.h"

#include <algorithm>
#include <cmath>

namespace urushi {

ImageRgbaF render_reference_sphere_map(const Brdf& brdf, std::span<const SphereLight> lights, int size,
                                       ThreadPool& pool) {
  ImageRgbaF map(size, size, RgbaF{0, 0, 0, 1});
  constexpr int kBand = 8;
  pool.parallel_for(static_cast<std::size_t>((size + kBand - 1) / kBand), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand, y1 = std::min(size, y0 + kBand);
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < size; ++x) {
        const glm::vec2 p = disc_position(x, y, size);
        const float r2 = glm::dot(p, p);
        if (r2 >= 1.0f) continue;
        const Rgb l = sphere_radiance(brdf, lights, glm::vec3(p, std::sqrt(1.0f - r2)));
        map.at(x, y) = {l.r, l.g, l.b, 1.0f};
      }
    }
  });
  extend_rim(map);
  return map;
}

}  // namespace urushi
