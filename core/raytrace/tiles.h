// The ray tracer's frame loop: the picture is cut into 16×16 tiles that the pool's threads take in any order;
// each pixel is computed by the caller's function from its own sample positions only, so the picture is
// bit-identical whatever the thread count.
//
// Samples are stratified within the pixel and jittered by a hash of (pixel, sample) — never by a per-thread
// random state: spp = 1 is the pixel centre exactly (what the rasterizer samples, for pixel-by-pixel
// comparisons); a square spp = n² is an n×n jittered grid; any other spp is N-rooks (Latin hypercube)
// sampling, one sample in each of spp columns and each of spp rows, the rows shuffled per pixel by the hash.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <glm/glm.hpp>
#include <mutex>
#include <span>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/image/image.h"

namespace urushi {

inline constexpr int kRayTileSize = 16;

// Pixel (x, y) in window coordinates (y up, row 0 at the bottom); `samples` are window-coordinate positions
// inside it, (x, y) ≤ sample ≤ (x + 1, y + 1) (the far edge only by rounding, in pixels far from 0); `worker`
// is in [0, pool.size()), for per-thread scratch.
using PixelFunction = std::function<RgbaF(int x, int y, std::span<const glm::vec2> samples, unsigned worker)>;
// Tiles finished so far and in all; calls never overlap and `done` counts up 1, 2, …, total.
using TileProgress = std::function<void(std::size_t done, std::size_t total)>;

// The sample positions of pixel (x, y), as render_tiles hands them over; spp ≥ 1.
void pixel_samples(int x, int y, int spp, std::vector<glm::vec2>& out);

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The picture top-down as ImageRgbaF stores it: window pixel (x, y) lands at image.at(x, height − 1 − y), so
// the result compares directly with Framebuffer::to_image_f().
ImageRgbaF render_tiles(ThreadPool& pool, int width, int height, int spp, const PixelFunction& pixel,
                        const TileProgress& progress = {});

// The same where only the window pixels [x0, x1) × [y0, y1) can show anything: the others are `outside`
// without a call (a small object on a large background costs only its own pixels).
ImageRgbaF render_tiles(ThreadPool& pool, int width, int height, int spp, const PixelFunction& pixel,
                        const TileProgress& progress, const PixelRect& active, const RgbaF& outside);

// The same loop handing the caller each row's run of pixels inside `active` at once (at most kRayTileSize), so
// that it can trace them in packets: row(y, x0, x1, samples, worker, out) fills out[0 … x1 − x0) for the pixels
// [x0, x1) of row y, `samples` holding their sample positions pixel after pixel, spp each (pixel_samples').
template <typename Row>
ImageRgbaF render_tile_rows_inline(ThreadPool& pool, int width, int height, int spp, Row&& row,
                                   const TileProgress& progress, const PixelRect& active, const RgbaF& outside) {
  ImageRgbaF image(width, height);
  const int tiles_x = (width + kRayTileSize - 1) / kRayTileSize;
  const int tiles_y = (height + kRayTileSize - 1) / kRayTileSize;
  const auto total = static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y);
  std::vector<std::vector<glm::vec2>> scratch(pool.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  pool.parallel_for(total, [&](std::size_t tile, unsigned worker) {
    const int x0 = static_cast<int>(tile % static_cast<std::size_t>(tiles_x)) * kRayTileSize;
    const int y0 = static_cast<int>(tile / static_cast<std::size_t>(tiles_x)) * kRayTileSize;
    const int x1 = std::min(width, x0 + kRayTileSize);
    std::vector<glm::vec2>& samples = scratch[worker];
    std::vector<glm::vec2> one_pixel;
    for (int y = y0; y < std::min(height, y0 + kRayTileSize); ++y) {
      RgbaF* out = &image.at(0, height - 1 - y);
      const bool inside = y >= active.y0 && y < active.y1;
      const int a0 = inside ? std::clamp(active.x0, x0, x1) : x1, a1 = inside ? std::clamp(active.x1, a0, x1) : x1;
      std::fill(out + x0, out + a0, outside);
      std::fill(out + a1, out + x1, outside);
      if (a0 == a1) continue;
      samples.clear();
      for (int x = a0; x < a1; ++x) {
        if (spp == 1) {
          samples.emplace_back(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
        } else {
          pixel_samples(x, y, spp, one_pixel);
          samples.insert(samples.end(), one_pixel.begin(), one_pixel.end());
        }
      }
      row(y, a0, a1, std::span<const glm::vec2>(samples), worker, out + a0);
    }
    if (progress) {
      const std::lock_guard lock(progress_mutex);
      progress(++done, total);
    }
  });
  return image;
}

// The same loop for any callable with PixelFunction's signature, compiled into it: for tracers whose pixels
// cost so little that a call through std::function per pixel shows (the nashiji kiosk's 1-spp pairs).
template <typename Pixel>
ImageRgbaF render_tiles_inline(ThreadPool& pool, int width, int height, int spp, Pixel&& pixel,
                               const TileProgress& progress, const PixelRect& active, const RgbaF& outside) {
  const auto per_pixel = static_cast<std::size_t>(spp);
  auto row = [&](int y, int x0, int x1, std::span<const glm::vec2> samples, unsigned worker, RgbaF* out) {
    for (int x = x0; x < x1; ++x)
      out[x - x0] = pixel(x, y, samples.subspan(static_cast<std::size_t>(x - x0) * per_pixel, per_pixel), worker);
  };
  return render_tile_rows_inline(pool, width, height, spp, row, progress, active, outside);
}

}  // namespace urushi
