// The tile loop: each kTileSize² tile is rasterized by one thread from the bins of every chunk in order
// (bins.h), so its pixels depend only on its bins and the picture is bit-identical whatever the thread count.
// With blending off, a first pass resolves coverage and depth into a per-pixel triangle id (coverage.h) and a
// second pass shades each visible pixel once (fragment.h's shade_visible): exactly the colour of the last
// fragment to pass its depth test, without texturing hidden surfaces. With blending on, fragments are shaded
// per 2×2 quad and blended in submission order (blend.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/raster/bins.h"
#include "core/raster/fragment.h"
#include "core/raster/rasterizer.h"

namespace urushi::raster {

// Rasterizes tile `tile` (row-major in a grid tiles_x wide) from the bins of chunks[0, active_chunks), clearing
// it first with `clear_first`. `ids` is the thread's per-pixel triangle id scratch, kept all kNoTriangle
// between tiles. Returns the fragments shaded.
std::size_t raster_tile(int tile, int tiles_x, const DrawState& state, const FragmentProgram& program,
                        const Rasterizer::ClearValues* clear_first, const Chunk* chunks, std::size_t active_chunks,
                        std::vector<std::uint32_t>& ids, Framebuffer& fb);

}  // namespace urushi::raster
