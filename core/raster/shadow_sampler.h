// Sampling a depth texture (ARB_depth_texture) with ARB_shadow's comparison, with llvmpipe 22.3's arithmetic
// (docs/fixed_function.md §18), one 2×2 pixel quad at a time like the colour samplers (sampler.h).
//
// The reference value r (r/q of eye-linear texgen) is compared with each texel the filter reads, giving 0 or 1
// per texel, and the comparisons — not the depths — are filtered: GL_NEAREST returns the one texel's result;
// GL_LINEAR weighs the four results as gallivm's masklerp does, (1 − a) where the left texel passes plus a where
// the right one does, per row, then lerps the rows by b in float. Depth textures are 32-bit float, so r is not
// clamped to [0, 1] first (llvmpipe clamps it for unorm depth formats only). The result is luminance: (L, L, L, 1).
// Without comparison the depth itself is returned the same way.
#pragma once

#include "core/raster/sampler.h"
#include "core/raster/state.h"
#include "core/raster/texture.h"

namespace urushi::sampling {

// Samples the lanes of `mask` at (s, t) comparing with `r`; other lanes of `out` are unspecified.
using SampleShadowFn = void (*)(const Texture&, const QuadCoords&, f32x4 r, unsigned mask, QuadTexels& out);

// The sampler for a depth texture's filter (GL_LINEAR_MIPMAP_LINEAR reads level 0 linearly: depth textures have
// no mip chain), wrap modes and comparison, compiled for the dispatched target (core/base/simd_targets.h).
SampleShadowFn select_shadow_sampler(Filter filter, Wrap wrap_s, Wrap wrap_t, ShadowCompare compare);

}  // namespace urushi::sampling
