// What the kiosk's frame spends beyond the paper's one pass (issue 21): each member is one fixed-function
// feature with the semantics of the OpenGL extension llvmpipe implements (docs/fixed_function.md), off by default
// so that a RenderLook left alone draws exactly the paper's frame.
#pragma once

namespace urushi {

// quality.shadow_min_share: a lamp with less than this share of the lamps' radiance casts no shadow; its share of
// each pixel still counts (and is never hidden), but its map is neither drawn nor read. On the built-in exhibit
// this share cuts the light from the camera (8 % of the radiance, its shadows mostly behind the pieces as the
// camera sees them), a quarter of the maps and of the mask's comparisons, for 0.03 (home) and 0.05 (turned) on
// the lacquer's mean ΔE00 (docs/fidelity.md, "Shadows"); cutting the cool light too (10 %) adds 0.15 more.
inline constexpr float kShadowMinShare = 0.09f;

struct RenderQuality {
  int samples = 1;             // ARB_multisample: 1 or 4 samples per pixel
  int anisotropy = 1;          // EXT_texture_filter_anisotropic: the makie texture's largest anisotropy, 1 to 16
  bool shadows = false;        // ARB_shadow: the lamps' shadow maps (core/render/shadow_maps.h)
  int shadow_map_size = 1024;  // their texels a side
  // The urushi lit through the coat, T(θi)·T(θo) (coat_transmittance.h): its irradiance per vertex, computed by
  // the kiosk, as the vertex colours instead of GL's lighting.
  bool coat_transmittance = false;
  // With `shadows`: every light's depth-only map, applied to the one pass's picture as a screen-space mask
  // (core/render/shadow_mask.h), instead of the key light's second pass.
  bool shadow_every_light = false;
  // With shadow_every_light: a lamp with less than this share of the lamps' radiance casts no shadow (its map is
  // neither drawn nor read; its share of each pixel stays lit): 0, every lamp casts (core/render/shadow_mask.h).
  float shadow_min_share = 0.0f;
  // A mirror piece's flat face mirrors the other pieces (planar_reflection.h): the user clip plane and the
  // stencil (docs/fixed_function.md §20, §21), weighted by the coat's Fresnel.
  bool reflections = false;
  bool operator==(const RenderQuality&) const = default;
};

}  // namespace urushi
