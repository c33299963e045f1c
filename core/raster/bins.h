// Binning: the triangles of a draw, set up in fixed chunks of the index buffer, sorted into kTileSize² screen
// tiles. Each chunk is set up and binned by one thread (rasterizer.cpp's phase 2) and keeps, per tile, the
// indices of its triangles that touch the tile in submission order; a tile's thread then reads the bins of
// every chunk in chunk order (tiles.h), which is submission order over the whole draw. A triangle is named in
// the tile passes by its triangle id, (chunk << 16) | index in the chunk.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/raster/rasterizer.h"
#include "core/raster/setup.h"

namespace urushi::raster {

inline constexpr std::size_t kChunkTriangles = 1024;  // setup work item; at most 7 clipped triangles each fit a uint16
inline constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;  // the triangle id of a pixel no triangle covers

// Starts loading `lines` cache lines from `address` (a hint; no effect on results).
inline void prefetch(const void* address, int lines) {
  for (int i = 0; i < lines; ++i) __builtin_prefetch(static_cast<const char*>(address) + 64 * i);
}

// The triangles one chunk of the index buffer set up, and their bins: the triangles touching tile t are
// entries[offsets[t] .. offsets[t+1]), in submission order.
// Aligned to keep chunks that different threads fill off each other's cache lines: appending a triangle writes
// the chunk's counters.
struct alignas(128) Chunk {
  SetupOutput triangles;
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint16_t> entries;
};

// Sorts the chunk's set-up triangles into the bins of a tiles_x-wide grid of tile_count tiles.
void bin_triangles(Chunk& chunk, int tiles_x, std::size_t tile_count);

}  // namespace urushi::raster
