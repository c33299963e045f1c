// The ray tracer's frame loop: the picture is cut into 16×16 tiles that the pool's threads take in any order;
// each pixel is computed by the caller's function from its own sample positions only, so the picture is
// bit-identical whatever the thread count.
//
// Samples are stratified within the pixel and jittered by a hash of (pixel, sample) — never by a per-thread
// random state: spp = 1 is the pixel centre exactly (what the rasterizer samples, for pixel-by-pixel
// comparisons); a square spp = n² is an n×n jittered grid; any other spp is N-rooks (Latin hypercube)
// sampling, one sample in each of spp columns and each of spp rows, the rows shuffled per pixel by the hash.
#pragma once

#include <cstddef>
#include <functional>
#include <glm/glm.hpp>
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

// The picture top-down as ImageRgbaF stores it: window pixel (x, y) lands at image.at(x, height − 1 − y), so
// the result compares directly with Framebuffer::to_image_f().
ImageRgbaF render_tiles(ThreadPool& pool, int width, int height, int spp, const PixelFunction& pixel,
                        const TileProgress& progress = {});

// The same where only the window pixels [x0, x1) × [y0, y1) can show anything: the others are `outside`
// without a call (a small object on a large background costs only its own pixels).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
ImageRgbaF render_tiles(ThreadPool& pool, int width, int height, int spp, const PixelFunction& pixel,
                        const TileProgress& progress, const PixelRect& active, const RgbaF& outside);

}  // namespace urushi
