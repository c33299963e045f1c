// The tile loop of a multisampled target (ARB_multisample, docs/fixed_function.md §17): coverage and depth per
// sample, the colour shaded once per pixel and triangle at the pixel's centre (llvmpipe without per-sample
// shading), written to the covered samples. A triangle is moved to each sample (coverage.h's at_sample): its
// edge constants and depth plane shifted by the sample's offset, so that the single-sample kernels (coverage.h,
// fragment.h, blend.h) draw sample s into the framebuffer's plane s. With blending off, the coverage pass does
// every sample of a triangle in one call (cover_samples), and the shading pass every sample of a quad
// (shade_visible_samples): each triangle that won any sample of a quad is shaded once, at the pixel centres,
// and its colour written to the samples it won. With blending on, each 2×2 quad is shaded once for the union
// of its samples' coverage and blended into each sample it covers, in submission order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/raster/bins.h"
#include "core/raster/fragment.h"
#include "core/raster/rasterizer.h"

namespace urushi::raster {

// raster_tile for a multisampled `fb`; `ids` (sample 0) and `sample_ids` (the others, kTileSize² each, one
// after the other) are the thread's triangle-id scratch buffers, kept all kNoTriangle between tiles. Returns the pixels
// shaded (a pixel once per triangle).
std::size_t raster_tile_multisampled(int tile, int tiles_x, const DrawState& state, const FragmentProgram& program,
                                     const Rasterizer::ClearValues* clear_first, const Chunk* chunks,
                                     std::size_t active_chunks, std::vector<std::uint32_t>& ids,
                                     std::vector<std::uint32_t>& sample_ids, Framebuffer& fb);

}  // namespace urushi::raster
