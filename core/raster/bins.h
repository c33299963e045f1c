// Binning: the triangles of a draw, set up in fixed chunks of the index buffer, sorted into kTileSize² screen
// tiles. Each chunk is set up and binned by one thread (rasterizer.cpp's phase 2) and keeps, per tile, the
// indices of its triangles that touch the tile in submission order; a tile's thread then reads the bins of
// every chunk in chunk order (tiles.h), which is submission order over the whole draw. A triangle is named in
// the tile passes by its triangle id, (chunk << 16) | index in the chunk.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/raster/rasterizer.h"
#include "core/raster/setup.h"

namespace urushi::raster {

inline constexpr std::size_t kChunkTriangles = 1024;  // setup work item; at most 7 clipped triangles each fit a uint16
inline constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;  // the triangle id of a pixel no triangle covers

// A rectangle of pixels, inclusive; empty while x0 > x1 (a tile's dirty rectangle starts so and grows).
struct TileRect {
  int x0, y0, x1, y1;
  bool empty() const { return x0 > x1; }
  void add(int ax0, int ay0, int ax1, int ay1) {
    x0 = std::min(x0, ax0);
    y0 = std::min(y0, ay0);
    x1 = std::max(x1, ax1);
    y1 = std::max(y1, ay1);
  }
};

// The pixels of tile `tile` (row-major in a grid tiles_x wide) in a width × height target.
inline TileRect tile_rect(int tile, int tiles_x, int width, int height) {
  const int x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
  return {x0, y0, std::min(width, x0 + kTileSize) - 1, std::min(height, y0 + kTileSize) - 1};
}

// Sets the slots of `dirty` in a tile's triangle ids (kTileSize² slots, the tile's origin at tx0, ty0) back to
// kNoTriangle, so that the scratch is all kNoTriangle between tiles.
inline void reset_ids(std::uint32_t* ids, int tx0, int ty0, const TileRect& dirty) {
  for (int y = dirty.y0; y <= dirty.y1; ++y) {
    std::uint32_t* row = ids + static_cast<std::size_t>(y - ty0) * kTileSize;
    std::fill(row + (dirty.x0 - tx0), row + (dirty.x1 - tx0) + 1, kNoTriangle);
  }
}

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
