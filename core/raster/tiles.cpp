#include "core/raster/tiles.h"

#include <algorithm>

#include "core/raster/blend.h"
#include "core/raster/coverage.h"

namespace urushi::raster {
namespace {

constexpr std::uint32_t kPrefetchAhead = 6;

}  // namespace

std::size_t raster_tile(int tile, int tiles_x, const DrawState& state, const FragmentProgram& program,
                        const Rasterizer::ClearValues* clear_first, const Chunk* chunks, std::size_t active_chunks,
                        std::vector<std::uint32_t>& ids, Framebuffer& fb) {
  const TileRect bounds = tile_rect(tile, tiles_x, fb.width(), fb.height());
  const int tx0 = bounds.x0, ty0 = bounds.y0, tx1 = bounds.x1, ty1 = bounds.y1;
  if (clear_first) fb.clear_rect(tx0, ty0, tx1, ty1, clear_first->colour, clear_first->depth);
  const bool deferred = state.blend == Blend::kOff;
  const bool test = state.depth_test, write_depth = state.depth_test && state.depth_write;
  // Kept all kNoTriangle between tiles: each tile resets only the rectangle it wrote.
  if (ids.size() != static_cast<std::size_t>(kTileSize) * kTileSize)
    ids.assign(static_cast<std::size_t>(kTileSize) * kTileSize, kNoTriangle);
  std::size_t shaded_here = 0;
  int dirty_x0 = tx1 + 1, dirty_y0 = ty1 + 1, dirty_x1 = tx0 - 1, dirty_y1 = ty0 - 1;  // phase 2 skips the rest
  for (std::size_t c = 0; c < active_chunks; ++c) {
    const Chunk& chunk = chunks[c];
    const std::uint32_t end = chunk.offsets[static_cast<std::size_t>(tile) + 1];
    for (std::uint32_t e = chunk.offsets[static_cast<std::size_t>(tile)]; e < end; ++e) {
      // Setup wrote megabytes since this record: ask for it a few triangles ahead (a 96-byte record spans two
      // cache lines), or the pass waits on memory for every small triangle.
      if (e + kPrefetchAhead < end) prefetch(&chunk.triangles.coverage(chunk.entries[e + kPrefetchAhead]), 2);
      const std::uint16_t index = chunk.entries[e];
      const TriangleCoverage& tri = chunk.triangles.coverage(index);
      const int x0 = std::max<int>(tri.x0, tx0), x1 = std::min<int>(tri.x1, tx1);
      const int y0 = std::max<int>(tri.y0, ty0), y1 = std::min<int>(tri.y1, ty1);
      const std::int64_t* edge_c = chunk.triangles.edge_constants(tri);
      if (x0 > x1 || y0 > y1) continue;
      if (deferred) {
        dirty_x0 = std::min(dirty_x0, x0);
        dirty_y0 = std::min(dirty_y0, y0);
        dirty_x1 = std::max(dirty_x1, x1);
        dirty_y1 = std::max(dirty_y1, y1);
        const std::uint32_t id = (static_cast<std::uint32_t>(c) << 16) | index;
        program.cover(tri, edge_c, x0, y0, x1, y1, tx1, fb,
                      ids.data() + static_cast<std::ptrdiff_t>(y0 - ty0) * kTileSize + (x0 - tx0), id);
      } else if (program.gouraud_only && tri.small() && state.colour_write) {
        shaded_here += blend_gouraud(state, tri, chunk.triangles.attributes(index), x0, y0, x1, y1, fb);
      } else {
        const TriangleAttributes attr = chunk.triangles.attributes(index);
        for (int qy = y0 & ~1; qy <= y1; qy += 2) {
          for (int qx = x0 & ~1; qx <= x1; qx += 2) {
            unsigned mask = 0;
            float z[4];
            for (int k = 0; k < 4; ++k) {
              int x = qx + (k & 1), y = qy + (k >> 1);
              if (x < x0 || x > x1 || y < y0 || y > y1) continue;
              if (!covers(tri, edge_c, x, y)) continue;
              z[k] = depth_at(tri.z, x, y);
              if (test && !depth_passes(state.depth_func, z[k], fb.depth_row(y)[x])) continue;
              mask |= 1u << k;
            }
            if (!mask) continue;
            QuadColour colour;
            shade_quad(program, attr, qx, qy, mask, colour);
            for (int k = 0; k < 4; ++k) {
              if (!(mask & (1u << k))) continue;
              int x = qx + (k & 1), y = qy + (k >> 1);
              if (write_depth) fb.depth_row(y)[x] = z[k];
              if (!state.colour_write) continue;
              float rgba[4];
              lane(colour, k, rgba);
              write_pixel(fb, state.blend, x, y, rgba);
              ++shaded_here;
            }
          }
        }
      }
    }
  }

  if (deferred) {
    // A depth-only draw (colour writes off) is done once coverage has tested and written the depths.
    if (state.colour_write)
      shaded_here +=
          program.shade_visible(program, chunks, ids.data(), tx0, ty0, dirty_x0, dirty_y0, dirty_x1, dirty_y1, fb);
    reset_ids(ids.data(), tx0, ty0, {dirty_x0, dirty_y0, dirty_x1, dirty_y1});
  }
  return shaded_here;
}

}  // namespace urushi::raster
