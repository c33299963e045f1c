// The screen-space shadow mask's per-pixel work (shadow_mask.h), vectorised: compiled once per instruction set by
// Highway's foreach_target (core/base/simd_targets.h) and picked by dynamic dispatch. A band of rows is taken back
// to eye space row by row (the inverse projection), each pixel's normal is made from its neighbours' eye points
// and every light's map is compared at the pixel, lane by lane, with the same float operations in the same order
// as the scalar formula of shadow_mask.cpp had them — glm's matrix and dot-product orders, std::min/max/clamp's
// comparisons, ARB_shadow's 2×2 LINEAR comparison — and no multiply-add, so every target gives the scalar
// formula's bits.
#pragma once

#include <array>
#include <cstddef>
#include <glm/glm.hpp>
#include <span>

#include "core/raster/framebuffer.h"

namespace urushi::shadow_kernel {

struct Light {
  float radiance = 0.0f;
  glm::vec3 towards{0, 0, 1};  // eye space, unit length
  bool casts = false;          // its map is read (else its share only counts)
  std::array<glm::vec4, 4> planes{};
  const float* depth = nullptr;  // the map's texels, row by row (width × height)
  int width = 0, height = 0;
};

// Scales r, g, b of the rows [y0, y1) of `picture` (one sample, float, with depth) by the lights' mask: the
// frame was drawn through the projection whose inverse is `unproject`.
void mask_band(Framebuffer& picture, const glm::mat4& unproject, int y0, int y1, std::span<const Light> lights);

}  // namespace urushi::shadow_kernel
