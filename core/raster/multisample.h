// The tile loop of a multisampled target (ARB_multisample, docs/fixed_function.md §17): coverage and depth per
// sample, the colour shaded once per pixel and triangle at the pixel's centre (llvmpipe without per-sample
// shading), written to the covered samples. A triangle is moved to each sample in turn (at_sample): its edge
// constants and depth plane shifted by the sample's offset, so the single-sample kernels (coverage.h,
// fragment.h, blend.h) draw sample s into the framebuffer's plane s. With blending off, sample 0's pass
// shades every visible pixel; each later sample then shades only the pixels where another triangle than
// sample 0's won it, and copies sample 0's colour where the same one did — a colour at the centre is the
// same for every sample of a pixel. With blending on, each 2×2 quad is shaded once for the union of its
// samples' coverage and blended into each sample it covers, in submission order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/raster/bins.h"
#include "core/raster/fragment.h"
#include "core/raster/rasterizer.h"

namespace urushi::raster {

// llvmpipe's lp_sample_pos_4x, (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875) from the
// pixel's corner in its rasterizer's y, which for a framebuffer object is GL's (row 0 at the bottom): here
// from the pixel's centre, in 1/256 pixel.
inline constexpr int kSampleOffsets[Framebuffer::kMaxSamples][2] = {{-32, -96}, {96, -32}, {-96, 32}, {32, 96}};

// `tri` as seen by sample s: K (or the 64-bit constants, into `shifted`, for a large triangle) and the depth
// plane moved by the sample's offset, so that pixel (x, y) of the result is the sample's point.
TriangleCoverage at_sample(const TriangleCoverage& tri, const std::int64_t* c, int s, std::int64_t shifted[3]);

// raster_tile for a multisampled `fb`; `ids` and `sample_ids` are the thread's two triangle-id scratch
// buffers, kept all kNoTriangle between tiles. Returns the pixels shaded (a pixel once per triangle).
std::size_t raster_tile_multisampled(int tile, int tiles_x, const DrawState& state, const FragmentProgram& program,
                                     const Rasterizer::ClearValues* clear_first, const Chunk* chunks,
                                     std::size_t active_chunks, std::vector<std::uint32_t>& ids,
                                     std::vector<std::uint32_t>& sample_ids, Framebuffer& fb);

}  // namespace urushi::raster
