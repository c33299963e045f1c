// The kiosk's multisample resolve (issue 21, item 3): the box filter of the samples' radiance, each sample's
// colour first clamped at zero. A sample of a partly covered pixel is shaded at the pixel's centre (ARB_multisample
// as llvmpipe does it: no centroid), outside the triangle, where the extrapolated Gouraud colour can be negative;
// the float frame keeps it (HDR, no fragment clamp), and averaged in it darkened the silhouette's pixel — and the
// shadow's MODULATE, scaling that negative towards zero, brightened it. Radiance is not negative: clamped, a mask
// in [0, 1] can only darken a sample, and pixels without negative samples keep the plain resolve's bits
// (Framebuffer::resolve_rows sums the planes in the same order).
#pragma once

#include "core/base/thread_pool.h"
#include "core/raster/framebuffer.h"

namespace urushi {

// `out` becomes the single-sample float frame of `frame`'s size: per pixel, ¼ (or 1/samples) of the sum over
// the samples of max(colour, 0) for r, g and b; alpha and depth as Framebuffer::resolve_rows gives them.
void resolve_radiance(const Framebuffer& frame, Framebuffer& out, ThreadPool& pool);

// dst's samples += src's samples (r, g and b), plane by plane: two passes of the same size and sample count
// drawn light by light join before the resolve, whose clamp then sees the sum of the lights.
void add_samples(const Framebuffer& src, Framebuffer& dst, ThreadPool& pool);

}  // namespace urushi
