// The makie texture the renderer of §4.3 blends with the sphere map, and the picture a curator checks it by.
//
// Display scaling: the kiosk multiplies the texture's RGB by the Gouraud lighting, so the residual plays the
// part of the urushi's Lambertian *reflectance*, not of a radiance. The residual (in the photo's linear
// units) is therefore multiplied by a per-channel `scale` before encoding: 1 / white, where white is the
// radiance of a white reference (reflectance 1) photographed under the same light, which also white-balances;
// or a plain 2^EV exposure; or 1 (the default: an sRGB photo's residual keeps its photo brightness). The
// scale is an explicit input, never derived from the picture's content, so the same inputs always give the
// same texture. The RGB are sRGB-encoded (correctly rounded, colour.h); alpha is p, linear (round-to-nearest
// of 255·p), because the renderer blends with it as a weight. The EXR form holds the same scaled residual and
// p, linear.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/image/image.h"
#include "core/makie/basis.h"

namespace urushi {

// RGB = sRGB(scale · residual), A = p, from decompose_makie's output.
ImageRgba8 makie_texture(const ImageRgbaF& decomposition, glm::vec3 scale, ThreadPool& pool);
// The same, linear: RGB = scale · residual, A = p.
ImageRgbaF makie_texture_linear(const ImageRgbaF& decomposition, glm::vec3 scale, ThreadPool& pool);

// Like the paper's Fig. 6: the photo, the alpha (p, white = all metal) and the residual side by side, each
// box-filtered down to at most `panel_width` pixels wide, labelled, with swatches of the colours used below.
// Photo and residual go through the same `scale`, so their brightness can be compared.
ImageRgba8 makie_preview(const ImageRgbaF& photo, const ImageRgbaF& decomposition, const MakieBasis& basis,
                         glm::vec3 scale, int panel_width = 480);

}  // namespace urushi
