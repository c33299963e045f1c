// Shadow maps for directional lights (issue 21, item 3): the scene's depth seen from the light through an
// orthographic projection fitted to the pieces' bounding sphere, drawn depth-only (DrawState::colour_write off)
// and taken over as a depth texture; a receiving draw reads it through eye-linear texgen, whose four planes are
// the rows of bias · light projection · light view · camera view⁻¹ (docs/fixed_function.md §18), and ARB_shadow's
// comparison. Against acne the R plane is moved towards the light by a constant depth bias (an orthographic
// map's depths are linear, so one constant suits the whole map); no polygon offset is needed.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <span>

#include "core/geometry/mesh.h"

namespace urushi {

struct ShadowProjection {
  glm::mat4 view{1.0f};        // world → light eye space, looking down −z towards the light's direction of travel
  glm::mat4 projection{1.0f};  // orthographic, holding the bounding sphere
  glm::mat4 view_projection() const { return projection * view; }
};

// The light shining from `towards_light` (world space, need not be unit length) over the sphere (centre, radius).
ShadowProjection fit_directional_shadow(glm::vec3 towards_light, glm::vec3 centre, float radius);
ShadowProjection fit_directional_shadow(glm::vec3 towards_light, const Bounds& bounds);
// Tighter: the projection's box fitted to `points` (the corners of the pieces' boxes) as the light sees them,
// so that the map's texels cover the pieces and not the corners of their bounding sphere's square. `texel_depth`
// is one map texel's size (the larger side, for a map of `size`²) in window-depth units, for the bias.
ShadowProjection fit_directional_shadow(glm::vec3 towards_light, std::span<const glm::vec3> points, int size,
                                        float& texel_depth);

// GL_EYE_PLANE for S, T, R and Q of a receiver drawn with the camera view `camera_view` (world → eye): texture
// coordinates (s, t) in [0, 1]² over the map and r the light-space window depth minus `bias`.
std::array<glm::vec4, 4> shadow_eye_planes(const ShadowProjection& light, const glm::mat4& camera_view, float bias);

}  // namespace urushi
