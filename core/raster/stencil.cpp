#include "core/raster/stencil.h"

#include <algorithm>
#include <bit>

#include "core/raster/blend.h"
#include "core/raster/coverage.h"

namespace urushi::raster {
namespace {

constexpr std::size_t kSlots = static_cast<std::size_t>(kTileSize) * kTileSize;

// The deferred coverage pass of one triangle on one sample plane, in submission order: every covered pixel's
// fragment through the stencil and depth tests (stencil_and_depth), leaving `id` in the slots (ids: the slot of
// pixel (x0, y0), rows kTileSize apart) of the fragments that passed both. Pixel by pixel: the ops make each
// fragment's test depend on the one before it, which no vector of pixels of different triangles would see.
// The depth is coverage.h's depth_at, the same float operations as cover(), so the same depths.
void cover_stencil(const DrawState& state, const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1,
                   int y1, Framebuffer& plane, std::uint32_t* ids, std::uint32_t id) {
  if (!tri.small()) {
    for (int y = y0; y <= y1; ++y) {
      float* depth = plane.depth_row(y);
      std::uint8_t* stencil = plane.stencil_row(y);
      std::uint32_t* id_row = ids + static_cast<std::ptrdiff_t>(y - y0) * kTileSize;
      for (int x = x0; x <= x1; ++x)
        if (covers(tri, c, x, y) && stencil_and_depth(state, depth_at(tri.z, x, y), depth[x], stencil[x]))
          id_row[x - x0] = id;
    }
    return;
  }
  // covers()'s K = k0 + a·(x − x0) + b·(y − y0) per edge, stepped by a along the row and b down: the same
  // integers, without multiplying per pixel.
  const int dx = x0 - tri.x0, dy = y0 - tri.y0;
  std::int32_t r0 = tri.k0[0] + tri.a[0] * dx + tri.b[0] * dy, r1 = tri.k0[1] + tri.a[1] * dx + tri.b[1] * dy,
               r2 = tri.k0[2] + tri.a[2] * dx + tri.b[2] * dy;
  for (int y = y0; y <= y1; ++y, r0 += tri.b[0], r1 += tri.b[1], r2 += tri.b[2]) {
    float* depth = plane.depth_row(y);
    std::uint8_t* stencil = plane.stencil_row(y);
    std::uint32_t* id_row = ids + static_cast<std::ptrdiff_t>(y - y0) * kTileSize;
    std::int32_t e0 = r0, e1 = r1, e2 = r2;
    for (int x = x0; x <= x1; ++x, e0 += tri.a[0], e1 += tri.a[1], e2 += tri.a[2])
      if ((e0 | e1 | e2) >= 0 && stencil_and_depth(state, depth_at(tri.z, x, y), depth[x], stencil[x]))
        id_row[x - x0] = id;
  }
}

// Whether the draw's ops can change no stencil value: then every fragment of a pixel meets the same stencil, and
// the test is a fixed mask over the tile for the whole draw.
bool writes_no_stencil(const StencilState& s) {
  return s.write_mask == 0 ||
         (s.fail == StencilOp::kKeep && s.depth_fail == StencilOp::kKeep && s.pass == StencilOp::kKeep);
}

// For a draw that writes no stencil and whose depth test can fail (LESS, LEQUAL): the depth of each pixel of
// `rect` whose stencil fails is set to −1, which no window z (clamped to [0, 1]) passes, and kept in `saved`
// (rows kTileSize apart from rect's corner), so that the vector coverage pass (coverage.h) leaves exactly the
// fragments that pass both tests; restore_depth puts the values back. Two passes over the rectangle instead of
// a scalar coverage pass over every triangle.
void hide_depth(const StencilState& s, Framebuffer& plane, const TileRect& rect, float* saved) {
  for (int y = rect.y0; y <= rect.y1; ++y) {
    const std::uint8_t* stencil = plane.stencil_row(y);
    float* depth = plane.depth_row(y);
    float* keep = saved + static_cast<std::ptrdiff_t>(y - rect.y0) * kTileSize;
    for (int x = rect.x0; x <= rect.x1; ++x) {
      if (stencil_passes(s, stencil[x])) continue;
      keep[x - rect.x0] = depth[x];
      depth[x] = -1.0f;
    }
  }
}

void restore_depth(const StencilState& s, Framebuffer& plane, const TileRect& rect, const float* saved) {
  for (int y = rect.y0; y <= rect.y1; ++y) {
    const std::uint8_t* stencil = plane.stencil_row(y);
    float* depth = plane.depth_row(y);
    const float* keep = saved + static_cast<std::ptrdiff_t>(y - rect.y0) * kTileSize;
    for (int x = rect.x0; x <= rect.x1; ++x)
      if (!stencil_passes(s, stencil[x])) depth[x] = keep[x - rect.x0];
  }
}

// Calls visit(c, index, tri, x0, y0, x1, y1) for each triangle binned to `tile`, in submission order, with its
// bounding box clipped to the tile's `bounds`, skipping those that miss it.
template <typename Visit>
void for_each_triangle(const Chunk* chunks, std::size_t active_chunks, int tile, const TileRect& bounds,
                       Visit&& visit) {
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
                         std::size_t active_chunks, int tile, const TileRect& bounds, Framebuffer& fb) {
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
  const TileRect bounds = tile_rect(tile, tiles_x, fb.width(), fb.height());
  const int tx0 = bounds.x0, ty0 = bounds.y0;
  if (clear_first) fb.clear_rect(bounds.x0, bounds.y0, bounds.x1, bounds.y1, clear_first->colour, clear_first->depth);
  if (state.blend != Blend::kOff) return blended_tile(state, program, chunks, active_chunks, tile, bounds, fb);

  const int samples = fb.samples();
  if (ids.size() != kSlots) ids.assign(kSlots, kNoTriangle);
  const std::size_t sample_slots = kSlots * static_cast<std::size_t>(samples - 1);
  if (sample_ids.size() < sample_slots) sample_ids.assign(sample_slots, kNoTriangle);
  std::uint32_t* slots[Framebuffer::kMaxSamples] = {ids.data()};
  for (int s = 1; s < samples; ++s) slots[s] = sample_ids.data() + static_cast<std::size_t>(s - 1) * kSlots;
  TileRect dirty{bounds.x1 + 1, bounds.y1 + 1, bounds.x0 - 1, bounds.y0 - 1};
  if (writes_no_stencil(state.stencil) && state.depth_test && state.depth_func != DepthFunc::kAlways) {
    // The stencil as a depth mask, then the coverage pass of a draw without it (tiles.cpp, multisample.cpp).
    for_each_triangle(chunks, active_chunks, tile, bounds,
                      [&](const Chunk&, std::size_t, std::uint16_t, const TriangleCoverage&, int x0, int y0, int x1,
                          int y1) { dirty.add(x0, y0, x1, y1); });
    if (dirty.empty()) return 0;
    thread_local std::vector<float> saved(kSlots * Framebuffer::kMaxSamples);
    auto plane = [&](int s) -> Framebuffer& { return samples == 1 ? fb : fb.sample_plane(s); };
    for (int s = 0; s < samples; ++s) hide_depth(state.stencil, plane(s), dirty, saved.data() + s * kSlots);
    for_each_triangle(chunks, active_chunks, tile, bounds,
                      [&](const Chunk& chunk, std::size_t c, std::uint16_t index, const TriangleCoverage& tri, int x0,
                          int y0, int x1, int y1) {
                        const std::uint32_t id = (static_cast<std::uint32_t>(c) << 16) | index;
                        const std::ptrdiff_t slot = static_cast<std::ptrdiff_t>(y0 - ty0) * kTileSize + (x0 - tx0);
                        const std::int64_t* edge_c = chunk.triangles.edge_constants(tri);
                        if (samples == 1)
                          return program.cover(tri, edge_c, x0, y0, x1, y1, bounds.x1, fb, slots[0] + slot, id);
                        std::uint32_t* at[Framebuffer::kMaxSamples];
                        for (int s = 0; s < samples; ++s) at[s] = slots[s] + slot;
                        program.cover_samples(tri, edge_c, x0, y0, x1, y1, bounds.x1, fb, at, id);
                      });
    for (int s = 0; s < samples; ++s) restore_depth(state.stencil, plane(s), dirty, saved.data() + s * kSlots);
  } else {
    for_each_triangle(chunks, active_chunks, tile, bounds,
                      [&](const Chunk& chunk, std::size_t c, std::uint16_t index, const TriangleCoverage& tri, int x0,
                          int y0, int x1, int y1) {
                        dirty.add(x0, y0, x1, y1);
                        const std::uint32_t id = (static_cast<std::uint32_t>(c) << 16) | index;
                        const std::ptrdiff_t slot = static_cast<std::ptrdiff_t>(y0 - ty0) * kTileSize + (x0 - tx0);
                        const std::int64_t* edge_c = chunk.triangles.edge_constants(tri);
                        if (samples == 1)
                          return cover_stencil(state, tri, edge_c, x0, y0, x1, y1, fb, slots[0] + slot, id);
                        for (int s = 0; s < samples; ++s) {
                          std::int64_t shifted[3];
                          const TriangleCoverage moved = at_sample(tri, edge_c, s, shifted);
                          cover_stencil(state, moved, moved.small() ? nullptr : shifted, x0, y0, x1, y1,
                                        fb.sample_plane(s), slots[s] + slot, id);
                        }
                      });
  }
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
