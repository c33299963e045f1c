#include "core/raster/bins.h"

namespace urushi::raster {

void bin_triangles(Chunk& chunk, int tiles_x, std::size_t tile_count) {
  chunk.offsets.assign(tile_count + 1, 0);
  auto for_each_tile = [&](const TriangleCoverage& tri, auto&& visit) {
    // Bounding boxes lie inside the viewport, so the coordinates are not negative.
    const unsigned tx0 = static_cast<unsigned>(tri.x0) / kTileSize, tx1 = static_cast<unsigned>(tri.x1) / kTileSize;
    const unsigned ty0 = static_cast<unsigned>(tri.y0) / kTileSize, ty1 = static_cast<unsigned>(tri.y1) / kTileSize;
    for (unsigned ty = ty0; ty <= ty1; ++ty)
      for (unsigned tx = tx0; tx <= tx1; ++tx) visit(std::size_t{ty} * static_cast<std::size_t>(tiles_x) + tx);
  };
  const std::size_t kept = chunk.triangles.size();
  for (std::size_t i = 0; i < kept; ++i)
    for_each_tile(chunk.triangles.coverage(i), [&](std::size_t t) { ++chunk.offsets[t + 1]; });
  for (std::size_t t = 0; t < tile_count; ++t) chunk.offsets[t + 1] += chunk.offsets[t];
  chunk.entries.resize(chunk.offsets[tile_count]);
  std::vector<std::uint32_t> fill(chunk.offsets.begin(), chunk.offsets.end() - 1);
  for (std::size_t i = 0; i < kept; ++i)
    for_each_tile(chunk.triangles.coverage(i),
                  [&](std::size_t t) { chunk.entries[fill[t]++] = static_cast<std::uint16_t>(i); });
}

}  // namespace urushi::raster
