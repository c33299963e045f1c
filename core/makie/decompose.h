// The per-texel decomposition of paper §4.2: p = min_l T′_l / m′_l over the basis' used components (Eq. 4),
// clamped to [0, 1], and the residual T − p·m (the urushi's part, Σ q_l·c_l of Eq. 1), clamped at zero.
//
// The loop is one pass over the photo in bands of rows on the thread pool; every texel depends only on its
// own photo texel, so the result is bit-identical at any thread count. Components left out of the min get
// ratio 2 (clamped away below) instead of a branch, so the loop is straight-line float code the compiler
// vectorises.
#pragma once

#include <cstddef>
#include <functional>

#include "core/base/thread_pool.h"
#include "core/image/image.h"
#include "core/makie/basis.h"

namespace urushi {

// RGB = the residual T − p·m in the photo's linear units, A = p. `photo` is linear radiance (its alpha is
// ignored here). `out` is resized if its size differs, and may be `photo` itself (in place: a 24-megapixel
// float output is 384 MB, and having the kernel hand out and zero fresh pages costs more than Eq. 4 does).
// `rows_done`, if given, is called from the workers with the number of rows finished (for a progress bar).
void decompose_makie(const ImageRgbaF& photo, const MakieBasis& basis, ImageRgbaF& out, ThreadPool& pool,
                     const std::function<void(std::size_t rows)>& rows_done = {});
ImageRgbaF decompose_makie(const ImageRgbaF& photo, const MakieBasis& basis, ThreadPool& pool);

// Share of texels with p > threshold (for the command's summary: "how much of the item is metal").
double metal_share(const ImageRgbaF& decomposition, float threshold = 0.05f);

}  // namespace urushi
