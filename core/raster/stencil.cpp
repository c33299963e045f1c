#include "core/raster/stencil.h"

#include <algorithm>
#include <bit>

#include "core/raster/blend.h"
#include "core/raster/coverage.h"

namespace urushi::raster {
namespace {

constexpr std::size_t kSlots = static_cast<std::size_t>(kTileSize) * kTileSize;

struct Rect {
  int x0, y0, x1, y1;
  bool empty() const { return x0 > x1; }
  void add(int ax0, int ay0, int ax1, int ay1) {
    x0 = std::min(x0, ax0);
    y0 = std::min(y0, ay0);
    x1 = std::max(x1, ax1);
    y1 = std::max(y1, ay1);
  }
};

// The deferred coverage pass of one triangle on one sample plane, in submission order: every covered pixel's
// fragment through the stencil and depth tests (stencil_and_depth), leaving `id` in the slots (ids: the slot of
// pixel (x0, y0), rows kTileSize apart) of the fragments that passed both. Pixel by pixel: the ops make each
// fragment's test depend on the one before it, which no vector of pixels of different triangles would see.
// The depth is coverage.h's depth_at, the same float operations as cover(), so the same depths.
void cover_stencil(const DrawState& state, const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1,
                   int y1, Framebuffer& plane, std::uint32_t* ids, std::uint32_t id) {
  for (int y = y0; y <= y1; ++y) {
    float* depth = plane.depth_row(y);
    std::uint8_t* stencil = plane.stencil_row(y);
    std::uint32_t* id_row = ids + static_cast<std::ptrdiff_t>(y - y0) * kTileSize - x0;
    for (int x = x0; x <= x1; ++x) {
      if (!covers(tri, c, x, y)) continue;
      if (stencil_and_depth(state, depth_at(tri.z, x, y), depth[x], stencil[x])) id_row[x] = id;
    }
  }
}

void reset_ids(std::uint32_t* ids, int tx0, int ty0, const Rect& dirty) {
  for (int y = dirty.y0; y <= dirty.y1; ++y) {
    std::uint32_t* row = ids + static_cast<std::size_t>(y - ty0) * kTileSize;
    std::fill(row + (dirty.x0 - tx0), row + (dirty.x1 - tx0) + 1, kNoTriangle);
  }
}

// Calls visit(c, index, tri, x0, y0, x1, y1) for each triangle binned to `tile`, in submission order, with its
// bounding box clipped to the tile's `bounds`, skipping those that miss it.
template <typename Visit>
void for_each_triangle(const Chunk* chunks, std::size_t active_chunks, int tile, const Rect& bounds, Visit&& visit) {
  for (std::size_t c = 0; c < active_chunks; ++c) {
    const Chunk& chunk = chunks[c];
    const std::uint32_t end = chunk.offsets[static_cast<std::size_t>(tile) + 1];
    for (std::uint32_t e = chunk.offsets[static_cast<std::size_t>(tile)]; e < end; ++e) {
      const std::uint16_t index = chunk.entries[e];
      const TriangleCoverage& tri = chunk.triangles.coverage(index);
      const int x0 = std::max<int>(tri.x0, bounds.x0), x1 = std::min<int>(tri.x1, bounds.x1);
      const int y0 = std::max<int>(tri.y0, bounds.y0), y1 = std::min<int>(tri.y1, bounds.y1);
      if (x0 > x1 || y0 > y1) continue;
      visit(chunk, c, index, tri, x0, y0, x1, y1);
    }
  }
}

// Blending on: each quad's samples through the tests in order, the quad shaded once for the union of the pixels
// that passed on any sample (at the pixel centres, as multisample.cpp's blended tile), and blended into each
// sample that passed. One sample: the ordered quads of tiles.cpp's blended path.
std::size_t blended_tile(const DrawState& state, const FragmentProgram& program, const Chunk* chunks,
                         std::size_t active_chunks, int tile, const Rect& bounds, Framebuffer& fb) {
  const int samples = fb.samples();
  std::size_t shaded = 0;
  for_each_triangle(chunks, active_chunks, tile, bounds,
                    [&](const Chunk& chunk, std::size_t, std::uint16_t index, const TriangleCoverage& tri, int x0,
                        int y0, int x1, int y1) {
                      TriangleCoverage moved[Framebuffer::kMaxSamples];
                      std::int64_t shifted[Framebuffer::kMaxSamples][3];
                      const std::int64_t* edge_c[Framebuffer::kMaxSamples];
                      Framebuffer* planes[Framebuffer::kMaxSamples];
                      if (samples == 1) {
                        moved[0] = tri;
                        edge_c[0] = chunk.triangles.edge_constants(tri);
                        planes[0] = &fb;
                      } else {
                        for (int s = 0; s < samples; ++s) {
                          moved[s] = at_sample(tri, chunk.triangles.edge_constants(tri), s, shifted[s]);
                          edge_c[s] = moved[s].small() ? nullptr : shifted[s];
                          planes[s] = &fb.sample_plane(s);
                        }
                      }
                      const TriangleAttributes attr = chunk.triangles.attributes(index);
                      for (int qy = y0 & ~1; qy <= y1; qy += 2) {
                        for (int qx = x0 & ~1; qx <= x1; qx += 2) {
                          unsigned masks[Framebuffer::kMaxSamples] = {}, any = 0;
                          for (int s = 0; s < samples; ++s) {
                            for (int k = 0; k < 4; ++k) {
                              const int x = qx + (k & 1), y = qy + (k >> 1);
                              if (x < x0 || x > x1 || y < y0 || y > y1) continue;
                              if (!covers(moved[s], edge_c[s], x, y)) continue;
                              if (stencil_and_depth(state, depth_at(moved[s].z, x, y), planes[s]->depth_row(y)[x],
                                                    planes[s]->stencil_row(y)[x]))
                                masks[s] |= 1u << k;
                            }
                            any |= masks[s];
                          }
                          if (!any || !state.colour_write) continue;
                          QuadColour colour;
                          shade_quad(program, attr, qx, qy, any, colour);
                          for (int s = 0; s < samples; ++s) {
                            for (int k = 0; k < 4; ++k) {
                              if (!(masks[s] & (1u << k))) continue;
                              float rgba[4];
                              lane(colour, k, rgba);
                              write_pixel(*planes[s], state.blend, qx + (k & 1), qy + (k >> 1), rgba);
                            }
                          }
                          shaded += static_cast<std::size_t>(std::popcount(any));
                        }
                      }
                    });
  return shaded;
}

}  // namespace

std::size_t raster_tile_stencil(int tile, int tiles_x, const DrawState& state, const FragmentProgram& program,
                                const Rasterizer::ClearValues* clear_first, const Chunk* chunks,
                                std::size_t active_chunks, std::vector<std::uint32_t>& ids,
                                std::vector<std::uint32_t>& sample_ids, Framebuffer& fb) {
  const int tx0 = (tile % tiles_x) * kTileSize, ty0 = (tile / tiles_x) * kTileSize;
  const Rect bounds{tx0, ty0, std::min(fb.width(), tx0 + kTileSize) - 1, std::min(fb.height(), ty0 + kTileSize) - 1};
  if (clear_first) fb.clear_rect(bounds.x0, bounds.y0, bounds.x1, bounds.y1, clear_first->colour, clear_first->depth);
  if (state.blend != Blend::kOff) return blended_tile(state, program, chunks, active_chunks, tile, bounds, fb);

  const int samples = fb.samples();
  if (ids.size() != kSlots) ids.assign(kSlots, kNoTriangle);
  const std::size_t sample_slots = kSlots * static_cast<std::size_t>(samples - 1);
  if (sample_ids.size() < sample_slots) sample_ids.assign(sample_slots, kNoTriangle);
  std::uint32_t* slots[Framebuffer::kMaxSamples] = {ids.data()};
  for (int s = 1; s < samples; ++s) slots[s] = sample_ids.data() + static_cast<std::size_t>(s - 1) * kSlots;
  Rect dirty{bounds.x1 + 1, bounds.y1 + 1, bounds.x0 - 1, bounds.y0 - 1};
  for_each_triangle(
      chunks, active_chunks, tile, bounds,
      [&](const Chunk& chunk, std::size_t c, std::uint16_t index, const TriangleCoverage& tri, int x0, int y0, int x1,
          int y1) {
        dirty.add(x0, y0, x1, y1);
        const std::uint32_t id = (static_cast<std::uint32_t>(c) << 16) | index;
        const std::ptrdiff_t slot = static_cast<std::ptrdiff_t>(y0 - ty0) * kTileSize + (x0 - tx0);
        const std::int64_t* edge_c = chunk.triangles.edge_constants(tri);
        if (samples == 1) return cover_stencil(state, tri, edge_c, x0, y0, x1, y1, fb, slots[0] + slot, id);
        for (int s = 0; s < samples; ++s) {
          std::int64_t shifted[3];
          const TriangleCoverage moved = at_sample(tri, edge_c, s, shifted);
          cover_stencil(state, moved, moved.small() ? nullptr : shifted, x0, y0, x1, y1, fb.sample_plane(s),
                        slots[s] + slot, id);
        }
      });
  if (dirty.empty()) return 0;
  std::size_t shaded = 0;
  // A stencil- or depth-only draw (colour writes off) is done once the tests have written their planes.
  if (state.colour_write) {
    shaded = samples == 1 ? program.shade_visible(program, chunks, slots[0], tx0, ty0, dirty.x0, dirty.y0, dirty.x1,
                                                  dirty.y1, fb)
                          : program.shade_visible_samples(program, chunks, slots, tx0, ty0, dirty.x0, dirty.y0,
                                                          dirty.x1, dirty.y1, fb);
  }
  for (int s = 0; s < samples; ++s) reset_ids(slots[s], tx0, ty0, dirty);
  return shaded;
}

}  // namespace urushi::raster
