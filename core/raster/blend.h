// Blending: fragments written into the framebuffer in submission order — replaced, added or alpha-blended, in
// float for float targets and as the unorm8 blend unit computes it for 8-bit ones — and the blended pass of
// untextured triangles (Gouraud colour only: the sphere maps' light meshes, §3.3), which walks each row's exact
// span (row_spans, coverage.h) instead of 2×2 quads.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/image/colour.h"
#include "core/raster/framebuffer.h"
#include "core/raster/setup.h"
#include "core/raster/state.h"

namespace urushi::raster {

inline std::uint32_t pack8(const float c[4]) {
  return std::uint32_t{float_to_unorm8(c[0])} | (std::uint32_t{float_to_unorm8(c[1])} << 8) |
         (std::uint32_t{float_to_unorm8(c[2])} << 16) | (std::uint32_t{float_to_unorm8(c[3])} << 24);
}

// Writes the fragment colour c (RGBA) at (x, y) with the draw's blend mode.
void write_pixel(Framebuffer& fb, Blend blend, int x, int y, const float c[4]);

// The blended fragments of an untextured triangle (small triangles only): see blend.cpp. Returns the fragments
// shaded.
std::size_t blend_gouraud(const DrawState& state, const TriangleCoverage& tri, TriangleAttributes attr, int x0, int y0,
                          int x1, int y1, Framebuffer& fb);

}  // namespace urushi::raster
