// The stencil test (docs/fixed_function.md §21): GL 1.x's glStencilFunc / glStencilOp / glStencilMask on an 8-bit
// stencil plane, as llvmpipe runs it, before the depth test. Draws with the stencil test on take their own tile
// loop (stencil.cpp), so that draws without it run exactly the loops of tiles.cpp and multisample.cpp, bit for
// bit and at their cost. That loop visits a tile's fragments in submission order, testing the stencil and the
// depth and applying the stencil ops fragment by fragment, so any op — kIncr under kEqual included, whose result
// depends on the earlier fragments of the same draw — gives what in-order GL gives. With blending off it is a
// deferred coverage pass: the ordered tests leave per pixel the last fragment that passed both, which is the
// fragment whose colour in-order shading would leave, and fragment.h's shade_visible shades it once. With
// blending on, fragments are shaded per 2×2 quad and blended in order, as blend.h's path does. Multisampled
// targets test and update each sample's stencil with that sample's own depth result (§17).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/raster/bins.h"
#include "core/raster/fragment.h"
#include "core/raster/rasterizer.h"
#include "core/raster/state.h"

namespace urushi::raster {

// (ref & value_mask) FUNC (stored & value_mask), GL's order of the operands.
inline bool stencil_passes(const StencilState& s, std::uint8_t stored) {
  const unsigned ref = s.ref & s.value_mask, value = stored & s.value_mask;
  switch (s.func) {
    case StencilFunc::kNever:
      return false;
    case StencilFunc::kLess:
      return ref < value;
    case StencilFunc::kLequal:
      return ref <= value;
    case StencilFunc::kGreater:
      return ref > value;
    case StencilFunc::kGequal:
      return ref >= value;
    case StencilFunc::kEqual:
      return ref == value;
    case StencilFunc::kNotequal:
      return ref != value;
    case StencilFunc::kAlways:
      return true;
  }
  return true;
}

// The value op makes of `stored`, before the write mask.
inline std::uint8_t stencil_result(StencilOp op, std::uint8_t ref, std::uint8_t stored) {
  switch (op) {
    case StencilOp::kKeep:
      return stored;
    case StencilOp::kZero:
      return 0;
    case StencilOp::kReplace:
      return ref;
    case StencilOp::kIncr:
      return stored == 0xff ? stored : static_cast<std::uint8_t>(stored + 1);
    case StencilOp::kDecr:
      return stored == 0 ? stored : static_cast<std::uint8_t>(stored - 1);
    case StencilOp::kInvert:
      return static_cast<std::uint8_t>(~stored);
    case StencilOp::kIncrWrap:
      return static_cast<std::uint8_t>(stored + 1);
    case StencilOp::kDecrWrap:
      return static_cast<std::uint8_t>(stored - 1);
  }
  return stored;
}

// op applied to `stored` under glStencilMask: the bits outside write_mask keep their values.
inline void apply_stencil_op(const StencilState& s, StencilOp op, std::uint8_t& stored) {
  const std::uint8_t result = stencil_result(op, s.ref, stored);
  stored = static_cast<std::uint8_t>((stored & ~s.write_mask) | (result & s.write_mask));
}

// One fragment through the stencil and depth tests in GL's order, with their writes; whether it passed both.
inline bool stencil_and_depth(const DrawState& state, float z, float& depth, std::uint8_t& stencil) {
  const StencilState& s = state.stencil;
  if (!stencil_passes(s, stencil)) {
    apply_stencil_op(s, s.fail, stencil);
    return false;
  }
  if (state.depth_test && !depth_passes(state.depth_func, z, depth)) {
    apply_stencil_op(s, s.depth_fail, stencil);
    return false;
  }
  apply_stencil_op(s, s.pass, stencil);
  if (state.depth_test && state.depth_write) depth = z;
  return true;
}

// raster_tile (tiles.h) or raster_tile_multisampled (multisample.h) for a draw with state.stencil.enabled, on a
// target whose stencil plane exists; the clear of `clear_first` covers colour and depth (the rasterizer clears
// the stencil). `ids` and `sample_ids` are the thread's triangle-id scratch, kept all kNoTriangle between tiles.
std::size_t raster_tile_stencil(int tile, int tiles_x, const DrawState& state, const FragmentProgram& program,
                                const Rasterizer::ClearValues* clear_first, const Chunk* chunks,
                                std::size_t active_chunks, std::vector<std::uint32_t>& ids,
                                std::vector<std::uint32_t>& sample_ids, Framebuffer& fb);

}  // namespace urushi::raster
