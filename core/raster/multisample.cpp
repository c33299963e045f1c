#include "core/raster/multisample.h"

#include <algorithm>
#include <bit>

#include "core/raster/blend.h"
#include "core/raster/coverage.h"

namespace urushi::raster {
namespace {

constexpr std::uint32_t kPrefetchAhead = 6;  // as tiles.cpp: setup wrote the records long before

std::size_t deferred_tile(const FragmentProgram& program, const Chunk* chunks, std::size_t active_chunks, int tile,
                          const TileRect& bounds, std::uint32_t* first_ids, std::uint32_t* sample_ids,
                          Framebuffer& fb) {
  const int tx0 = bounds.x0, ty0 = bounds.y0;
  constexpr std::size_t kSlots = static_cast<std::size_t>(kTileSize) * kTileSize;
  TileRect dirty{bounds.x1 + 1, bounds.y1 + 1, bounds.x0 - 1, bounds.y0 - 1};
  std::uint32_t* ids[Framebuffer::kMaxSamples] = {first_ids};
  for (int s = 1; s < fb.samples(); ++s) ids[s] = sample_ids + static_cast<std::size_t>(s - 1) * kSlots;
  for (std::size_t c = 0; c < active_chunks; ++c) {
    const Chunk& chunk = chunks[c];
    const std::uint32_t end = chunk.offsets[static_cast<std::size_t>(tile) + 1];
    for (std::uint32_t e = chunk.offsets[static_cast<std::size_t>(tile)]; e < end; ++e) {
      if (e + kPrefetchAhead < end) prefetch(&chunk.triangles.coverage(chunk.entries[e + kPrefetchAhead]), 2);
      const std::uint16_t index = chunk.entries[e];
      const TriangleCoverage& tri = chunk.triangles.coverage(index);
      const int x0 = std::max<int>(tri.x0, bounds.x0), x1 = std::min<int>(tri.x1, bounds.x1);
      const int y0 = std::max<int>(tri.y0, bounds.y0), y1 = std::min<int>(tri.y1, bounds.y1);
      if (x0 > x1 || y0 > y1) continue;
      dirty.add(x0, y0, x1, y1);
      const std::ptrdiff_t slot = static_cast<std::ptrdiff_t>(y0 - ty0) * kTileSize + (x0 - tx0);
      std::uint32_t* slots[Framebuffer::kMaxSamples];
      for (int s = 0; s < fb.samples(); ++s) slots[s] = ids[s] + slot;
      program.cover_samples(tri, chunk.triangles.edge_constants(tri), x0, y0, x1, y1, bounds.x1, fb, slots,
                            (static_cast<std::uint32_t>(c) << 16) | index);
    }
  }
  if (dirty.empty()) return 0;  // no triangle in this tile
  const std::size_t shaded =
      program.shade_visible_samples(program, chunks, ids, tx0, ty0, dirty.x0, dirty.y0, dirty.x1, dirty.y1, fb);
  for (int s = 0; s < fb.samples(); ++s) reset_ids(ids[s], tx0, ty0, dirty);
  return shaded;
}

std::size_t blended_tile(const DrawState& state, const FragmentProgram& program, const Chunk* chunks,
                         std::size_t active_chunks, int tile, const TileRect& bounds, Framebuffer& fb) {
  const bool test = state.depth_test, write_depth = state.depth_test && state.depth_write;
  const int samples = fb.samples();
  std::size_t shaded = 0;
  for (std::size_t c = 0; c < active_chunks; ++c) {
    const Chunk& chunk = chunks[c];
    const std::uint32_t end = chunk.offsets[static_cast<std::size_t>(tile) + 1];
    for (std::uint32_t e = chunk.offsets[static_cast<std::size_t>(tile)]; e < end; ++e) {
      const std::uint16_t index = chunk.entries[e];
      const TriangleCoverage& tri = chunk.triangles.coverage(index);
      const int x0 = std::max<int>(tri.x0, bounds.x0), x1 = std::min<int>(tri.x1, bounds.x1);
      const int y0 = std::max<int>(tri.y0, bounds.y0), y1 = std::min<int>(tri.y1, bounds.y1);
      if (x0 > x1 || y0 > y1) continue;
      TriangleCoverage moved[Framebuffer::kMaxSamples];
      std::int64_t shifted[Framebuffer::kMaxSamples][3];
      for (int s = 0; s < samples; ++s) moved[s] = at_sample(tri, chunk.triangles.edge_constants(tri), s, shifted[s]);
      const TriangleAttributes attr = chunk.triangles.attributes(index);
      for (int qy = y0 & ~1; qy <= y1; qy += 2) {
        for (int qx = x0 & ~1; qx <= x1; qx += 2) {
          unsigned masks[Framebuffer::kMaxSamples] = {}, any = 0;
          float z[Framebuffer::kMaxSamples][4];
          for (int s = 0; s < samples; ++s) {
            const std::int64_t* edge_c = moved[s].small() ? nullptr : shifted[s];
            for (int k = 0; k < 4; ++k) {
              const int x = qx + (k & 1), y = qy + (k >> 1);
              if (x < x0 || x > x1 || y < y0 || y > y1) continue;
              if (!covers(moved[s], edge_c, x, y)) continue;
              z[s][k] = depth_at(moved[s].z, x, y);
              if (test && !depth_passes(state.depth_func, z[s][k], fb.sample_plane(s).depth_row(y)[x])) continue;
              masks[s] |= 1u << k;
            }
            any |= masks[s];
          }
          if (!any) continue;
          QuadColour colour;
          shade_quad(program, attr, qx, qy, any, colour);
          for (int s = 0; s < samples; ++s) {
            Framebuffer& plane = fb.sample_plane(s);
            for (int k = 0; k < 4; ++k) {
              if (!(masks[s] & (1u << k))) continue;
              const int x = qx + (k & 1), y = qy + (k >> 1);
              if (write_depth) plane.depth_row(y)[x] = z[s][k];
              float rgba[4];
              lane(colour, k, rgba);
              write_pixel(plane, state.blend, x, y, rgba);
            }
          }
          shaded += static_cast<std::size_t>(std::popcount(any));
        }
      }
    }
  }
  return shaded;
}

}  // namespace

std::size_t raster_tile_multisampled(int tile, int tiles_x, const DrawState& state, const FragmentProgram& program,
                                     const Rasterizer::ClearValues* clear_first, const Chunk* chunks,
                                     std::size_t active_chunks, std::vector<std::uint32_t>& ids,
                                     std::vector<std::uint32_t>& sample_ids, Framebuffer& fb) {
  const TileRect bounds = tile_rect(tile, tiles_x, fb.width(), fb.height());
  if (clear_first) fb.clear_rect(bounds.x0, bounds.y0, bounds.x1, bounds.y1, clear_first->colour, clear_first->depth);
  if (state.blend != Blend::kOff) return blended_tile(state, program, chunks, active_chunks, tile, bounds, fb);
  const std::size_t slots = static_cast<std::size_t>(kTileSize) * kTileSize;
  if (ids.size() != slots) ids.assign(slots, kNoTriangle);
  const std::size_t sample_slots = slots * static_cast<std::size_t>(fb.samples() - 1);
  if (sample_ids.size() != sample_slots) sample_ids.assign(sample_slots, kNoTriangle);
  return deferred_tile(program, chunks, active_chunks, tile, bounds, ids.data(), sample_ids.data(), fb);
}

}  // namespace urushi::raster
