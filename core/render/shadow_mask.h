// Every light's shadow at the cost of depth-only draws (issue 21, item 3, second round): instead of a second
// shading pass for the key light (shadow_pass.h), each light gets its own depth-only shadow map, and after the
// one pass has been drawn (unshadowed, every light summed) a screen-space pass reads the frame's depth, takes
// each pixel back to eye space through the inverse projection and compares it with every map — the same eye
// planes (shadow_eye_planes) and 2×2 LINEAR comparison as the ARB_shadow sampler — and scales the pixel's
// radiance by 1 − Σᵢ shareᵢ·(1 − litᵢ). The pass does not know each light's part of the pixel's radiance, so it
// estimates it as the Gouraud colour has it: light i's share is its radiance × max(N·Lᵢ, 0) against the sum over
// the lights, N the normal of the depth buffer's surface (the cross product of the eye-space
// differences to the neighbours, on each axis the one nearer in depth). A face turned from a light then loses
// nothing for that light's map (the Gouraud colour has none of it), and the coat's highlight is scaled as the
// diffuse light. The dim ambient is not a share of its own: a pixel hidden from every light it faces is
// scaled to black, as the one-light MODULATE does, because the coat's highlight of a light (tens of times the
// diffuse radiance) would otherwise shine through a shadow at the ambient's share. No rasterizer feature is added: the
// maps are ordinary depth-only draws and the pass runs over the resolved float frame before the tone map, in bands of
// rows on the pool, each through the vectorised kernel of shadow_mask_kernel.h (one formula, the same bits on every
// instruction set: tests/render/shadow_mask_test.cpp keeps the scalar formula as its reference).
#pragma once

#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/raster/framebuffer.h"
#include "core/render/render_quality.h"
#include "core/render/shadow_pass.h"

namespace urushi {

struct LightShadow {
  KeyShadow map;
  glm::vec3 towards{0, 0, 1};  // eye space, unit length
  float radiance = 0.0f;       // intensity × luminance
  // A light whose share counts but which nobody shadows (the room's light, room_light.h: it comes from the
  // whole environment, not from one direction a map could hold); its map is not drawn or read.
  bool casts = true;
};

// The light's radiance and direction (eye space) for its mask; its map is drawn by render_key_shadow.
void set_light(const SphereLight& light, glm::vec3 towards, LightShadow& shadow);

// Sets `casts` of each of `lamps` (set_light first): its share of their summed radiance is at least `min_share`
// (0: every lamp casts; kShadowMinShare in render_quality.h says why 0.09).
void choose_casting_lamps(std::span<LightShadow> lamps, float min_share);

// Scales the r, g, b of every pixel of `picture` (one sample, float, with its depth; depth 1 is the cleared
// background and left alone) drawn through `projection` by the lights' masks.

void apply_shadow_masks(Framebuffer& picture, const glm::mat4& projection, std::span<const LightShadow> shadows,
                        ThreadPool& pool);

}  // namespace urushi
