// Built-in pictures for the demo scene, the conformance scenes and the benchmarks, made procedurally so that
// they need no files: a makie texture (RGB = the coloured urushi, alpha = the fraction p of the surface the
// gold powder covers, paper §4.2) and a sphere map of a gold finish under one light (paper §3.2, Fig. 4).
// They stand in until the BRDF, sphere-map and makie modules make the real ones from measurements and photos.
#pragma once

#include <glm/glm.hpp>

#include "core/base/thread_pool.h"
#include "core/image/image.h"

namespace urushi {

// A size×size makie pattern: black (roiro) ground, a band of red (shu) urushi, waves (seigaiha) and a scatter of
// sprinkled gold whose density fades at the edges (bokashi). RGB is sRGB-encoded, alpha linear.
ImageRgba8 make_demo_makie_texture(int size);

// The same pattern as a photograph of the item under a white light of unit irradiance, so that radiance is
// reflectance (paper Eq. 1: T = p·m + Σ q_l·c_l, with black and red urushi and gold), with the colours the
// decomposition needs: what a curator would photograph, for the built-in exhibit.
struct DemoMakiePhoto {
  ImageRgbaF radiance;  // rows top-down, alpha 1
  glm::vec3 black, red, gold;
};
DemoMakiePhoto make_demo_makie_photo(int size);

// The built-in exhibit's makie texture: the photo above decomposed by the makie pipeline (core/makie, Eqs. 3–4):
// RGB the residual urushi reflectance (linear), alpha the recovered metal fraction p.
ImageRgbaF make_demo_makie_residual(int size, ThreadPool& pool);

// A size×size sphere map (docs/fixed_function.md §7's layout; rows top-down, as files store them) of a gold metallic
// finish lit from `light` (eye space, towards the light), sRGB-encoded. Texels outside the unit disc repeat the
// rim so that filtering at the rim does not darken it.
ImageRgba8 make_demo_sphere_map(int size, glm::vec3 light);

}  // namespace urushi
