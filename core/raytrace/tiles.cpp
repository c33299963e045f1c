#include "core/raytrace/tiles.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include "core/base/hash.h"

namespace urushi {
namespace {

// A uniform number in [0, 1) for dimension `d` of sample `s` of pixel (x, y).
float jitter(int x, int y, int s, int d) {
  const std::uint32_t h = hash2(hash2(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y)),
                                static_cast<std::uint32_t>(s) * 2u + static_cast<std::uint32_t>(d));
  return static_cast<float>(h >> 8) * 0x1p-24f;
}

}  // namespace

void pixel_samples(int x, int y, int spp, std::vector<glm::vec2>& out) {
  assert(spp >= 1);
  out.resize(static_cast<std::size_t>(spp));
  const glm::vec2 corner(static_cast<float>(x), static_cast<float>(y));
  if (spp == 1) {
    out[0] = corner + 0.5f;
    return;
  }
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp))));
  if (n * n == spp) {
    const float cell = 1.0f / static_cast<float>(n);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const int s = j * n + i;
        out[s] = corner + glm::vec2((static_cast<float>(i) + jitter(x, y, s, 0)) * cell,
                                    (static_cast<float>(j) + jitter(x, y, s, 1)) * cell);
      }
    }
    return;
  }
  // N-rooks: sample s in column s and in row rows[s], a permutation shuffled (Fisher–Yates) by the hash. The
  // row indices live in out[].y until they become positions.
  for (int s = 0; s < spp; ++s) out[s].y = static_cast<float>(s);
  for (int s = spp - 1; s > 0; --s) {
    const int other = std::min(s, static_cast<int>(jitter(x, y, s, 1) * static_cast<float>(s + 1)));
    std::swap(out[s].y, out[other].y);
  }
  const float cell = 1.0f / static_cast<float>(spp);
  for (int s = 0; s < spp; ++s) {
    // A second, independent jitter for y: dimension 1 was spent on the shuffle.
    const float jy = jitter(x + 0x10000, y, s, 0);
    out[s] = corner + glm::vec2((static_cast<float>(s) + jitter(x, y, s, 0)) * cell, (out[s].y + jy) * cell);
  }
}

ImageRgbaF render_tiles(ThreadPool& pool, int width, int height, int spp, const PixelFunction& pixel,
                        const TileProgress& progress) {
  return render_tiles(pool, width, height, spp, pixel, progress, PixelRect{0, 0, width, height}, RgbaF{});
}

ImageRgbaF render_tiles(ThreadPool& pool, int width, int height, int spp, const PixelFunction& pixel,
                        const TileProgress& progress, const PixelRect& active, const RgbaF& outside) {
  assert(width >= 0 && height >= 0 && spp >= 1);
  return render_tiles_inline(pool, width, height, spp, pixel, progress, active, outside);
}

}  // namespace urushi
