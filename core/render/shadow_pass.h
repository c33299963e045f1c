// The kiosk's shadow pass (issue 21, item 3): before the pieces are drawn, their depth is drawn from the key
// light — the exhibit light with the most radiance — into a square map, depth only, through the orthographic
// projection of shadow_maps.h fitted to the corners of the pieces' boxes as the light sees them, in the
// camera's eye space (the lights live there).
// The pieces' draw then reads the map on texture unit 3 through eye-linear texgen and ARB_shadow's LINEAR
// comparison, MODULATEing the fragment. The sphere maps and the Gouraud colour sum every light, so with more
// than one light the key light is drawn in a pass of its own (its own sphere maps, shadowed) into a second
// float frame, deferred as the first pass is (a blended pass on the first pass's depths shades every fragment
// through the slower per-fragment path), and added to the others' pass; a mask on the one pass would darken
// every light's share where the key light is hidden (docs/fidelity.md measured both).
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <span>

#include "core/base/thread_pool.h"
#include "core/raster/framebuffer.h"
#include "core/raster/rasterizer.h"
#include "core/raster/texture.h"
#include "core/render/exhibit_renderer.h"
#include "core/spheremap/sphere_map.h"

namespace urushi {

// Shadow-map texels of peter-panning traded against acne: the R plane's bias is this many texels' size in
// depth (a surface at 72° to the light rises 3 texels over one).
inline constexpr float kShadowBiasTexels = 3.0f;

struct KeyShadow {
  Framebuffer depth;  // kept from frame to frame
  Texture texture;
  std::array<glm::vec4, 4> eye_planes{};
};

// The light with the largest intensity × luminance (the first of equals), or lights.size() when there is none.
std::size_t key_light(std::span<const SphereLight> lights);

// Draws the pieces' depth as seen from `towards_light` (eye space) into a size × size map and makes `out` the
// texture and eye planes for the pieces' draw (whose model-view is view · piece.model).
void render_key_shadow(Rasterizer& rasterizer, std::span<const RenderPiece> pieces, const glm::mat4& view,
                       glm::vec3 towards_light, int size, KeyShadow& out);

// dst.rgb += src.rgb, pixel by pixel (dst's alpha kept), on the pool: the key light's pass, drawn deferred into
// a frame of its own, joins the others' (two float frames of the same size).
void add_light_pass(const Framebuffer& src, Framebuffer& dst, ThreadPool& pool);

}  // namespace urushi
